// The demo page: load a cloud (parse worker), show it with three.js as stippling, and reduce it
// from the camera's position in pools of wasm workers (pitsil/pool): in live mode a preview on a
// subsample while the camera moves and the full result once it rests (live.js), else on the
// Reduce button. Shows, counts and downloads the result.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Pool } from 'pitsil/pool';
import { writePly } from './parse.js';
import { LiveScheduler } from './live.js';
import { autoDotRadius, dotMaterial, screenFootprint, setDotRadius, strideSample } from './stipple.js';
import { init, defaultOptions, previewIndices } from 'pitsil';

const $ = (id) => document.getElementById(id);
const statusEl = $('status');
const params = new URLSearchParams(location.search);
const flag = (key, dflt) => (params.has(key) ? !['0', 'false', 'no', 'off'].includes(params.get(key)) : dflt);

const COLORS = {
  input: 0x9a9a9a, visible: 0x6fa8dc, pits: 0xd9534f, sils: 0x2e9e4f, result: 0x141414,
};
const LAYERS = ['input', 'visible', 'pits', 'sils', 'result'];
/** Live mode (`?live=0` turns it off). */
const LIVE = flag('live', true);
/** Time without camera change after which the full result is computed. */
const REST_MS = 150;
/**
 * Previews reduce at most this many points: the subsample factor is 16, doubled until the
 * subsample fits (1M points: 32; 4M: 128). 32k points reduce in 50-90 ms in one wasm worker
 * (SPEED.md); twice as many take about twice as long, over the 100 ms target.
 */
const PREVIEW_MAX_POINTS = 32768;
/** The default view: like the CLI's `--view 0,0`, 1.5 bounding-box diagonals from the centre. */
const VIEW_DISTANCE = 1.5;
/** Points sampled to measure where the cloud lands on screen (dot sizes, framing). */
const FOOTPRINT_SAMPLE = 8192;
/** Front direction of the default view for each up axis (for +Y up the CLI's default, from +Z). */
const FRONT = {
  y: [0, 0, 1], '-y': [0, 0, -1], z: [0, -1, 0], '-z': [0, 1, 0], x: [0, 0, 1], '-x': [0, 0, 1],
};
const UP = {
  x: [1, 0, 0], y: [0, 1, 0], z: [0, 0, 1], '-x': [-1, 0, 0], '-y': [0, -1, 0], '-z': [0, 0, -1],
};

// ------------------------------------------------------------------ view
const view = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(0xffffff, 1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
camera.position.set(0, 0, 3);
let controls = null;

/** (Re)creates the orbit controls: they read `camera.up` when made. */
function makeControls() {
  const target = controls ? controls.target.clone() : new THREE.Vector3();
  if (controls) controls.dispose();
  controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;
  controls.target.copy(target);
  controls.addEventListener('change', onControlsChange);
}

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  render();
}

/** Dot radii from the screen-space density of each layer, then draws. */
function render() {
  if (state.sample) {
    camera.updateMatrixWorld();
    const w = view.clientWidth, h = view.clientHeight;
    const fp = screenFootprint(camera, state.sample, w, h);
    const scale = Number($('point-size').value) * renderer.getPixelRatio();
    for (const p of Object.values(state.layers)) {
      const factor = p.userData.factor;
      // A preview stands for `factor` times as many points: its dots are sqrt(factor) larger.
      const r = autoDotRadius(fp.area, p.userData.count * factor * fp.inside) * Math.sqrt(factor);
      setDotRadius(p.material, r * scale);
    }
  }
  renderer.render(scene, camera);
}
window.addEventListener('resize', resize);

// ------------------------------------------------------------------ state
const state = {
  cloud: null, // { name, positions (Float64Array), fileIndex, total, dropped, center, up, diag }
  geometry: null,
  sample: null, // Float32Array: a stride sample of the scene positions (screenFootprint)
  layers: {}, // name -> THREE.Points
  result: null, // the last full result drawn
  shown: null, // { stage, viewpoint, selected, latencyMs }: the last result drawn
  lastPreview: null, // the last preview drawn (shown while the camera moves)
  pool: null, // full reductions
  fullAbort: null, // the AbortController of the full reduction in flight
  previewPool: null, // previews, on the subsample `preview`
  preview: null, // { factor, seed, indices (Uint32Array, ascending) }
  exact: null, // { viewpoint, cameraAt }: a viewpoint given exactly, valid while the camera stays there
  loading: false,
  moving: false, // true while the page itself moves the camera
};

function setStatus(text, kind = 'info') {
  statusEl.textContent = text;
  statusEl.classList.toggle('error', kind === 'error');
  statusEl.dataset.state = kind;
  if (kind === 'error') statusEl.dataset.error = text; else delete statusEl.dataset.error;
}
function setActivity(text) { $('activity').textContent = text; }

function fmt(n) { return Number(n).toLocaleString('en-US'); }
function ms(t) { return t < 10 ? `${t.toFixed(1)} ms` : t < 10000 ? `${Math.round(t)} ms` : `${(t / 1000).toFixed(1)} s`; }
const vpText = (v) => v.map((x) => +x.toPrecision(7)).join(', ');

function clearLayers(names) {
  for (const name of names) {
    const p = state.layers[name];
    if (!p) continue;
    scene.remove(p);
    if (p.geometry !== state.geometry) p.geometry.dispose();
    delete state.layers[name];
  }
}

/**
 * One material per layer, kept for the page's lifetime: every result reuses them, so no result
 * waits for a shader program to be compiled again (which takes long where WebGL runs on the
 * CPU, as in headless Chromium).
 */
const layerMaterials = Object.fromEntries(LAYERS.map((name) => [name, dotMaterial(COLORS[name])]));

/**
 * Shows the points `indices` (all when null) of the cloud as layer `name`; `factor` > 1 for a
 * preview. A layer of some points holds its own copy of their positions: disposing a geometry
 * frees its attributes' GPU buffers, so layers must not share the cloud's (which would then be
 * uploaded again, all of it, with every result).
 */
function addLayer(name, indices, factor = 1) {
  let g = state.geometry;
  if (indices) {
    const all = state.geometry.getAttribute('position').array;
    const xyz = new Float32Array(3 * indices.length);
    for (let k = 0; k < indices.length; k++) {
      const i = 3 * indices[k];
      xyz[3 * k] = all[i];
      xyz[3 * k + 1] = all[i + 1];
      xyz[3 * k + 2] = all[i + 2];
    }
    g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
    g.boundingSphere = state.geometry.boundingSphere;
  }
  const pts = new THREE.Points(g, layerMaterials[name]);
  pts.frustumCulled = false;
  pts.renderOrder = LAYERS.indexOf(name);
  pts.userData = { count: indices ? indices.length : state.cloud.positions.length / 3, factor };
  pts.visible = $(`show-${name}`).checked;
  scene.add(pts);
  state.layers[name] = pts;
}

function showCloud(c) {
  clearLayers(LAYERS);
  if (state.geometry) state.geometry.dispose();
  state.result = null;
  state.shown = null;
  state.lastPreview = null;
  state.shownOnce = false;
  state.exact = null;
  const n = c.positions.length / 3;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < n; i++) {
    for (let a = 0; a < 3; a++) {
      const v = c.positions[3 * i + a];
      if (v < lo[a]) lo[a] = v;
      if (v > hi[a]) hi[a] = v;
    }
  }
  // Render relative to the box centre (float32 on the GPU); viewpoints add it back in float64.
  c.center = [0, 1, 2].map((a) => (lo[a] + hi[a]) / 2);
  // The CLI's diagonal (scaled so that huge extents do not overflow).
  const ext = [0, 1, 2].map((a) => hi[a] - lo[a]);
  const m = Math.max(...ext);
  c.diag = m > 0 ? m * Math.hypot(ext[0] / m, ext[1] / m, ext[2] / m) : Number.MIN_VALUE;
  const rel = new Float32Array(3 * n);
  for (let i = 0; i < 3 * n; i++) rel[i] = c.positions[i] - c.center[i % 3];
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(rel, 3));
  g.computeBoundingSphere();
  state.geometry = g;
  state.sample = strideSample(rel, FOOTPRINT_SAMPLE);
  const r = Math.max(g.boundingSphere.radius, 1e-300);
  camera.near = r / 1000;
  camera.far = r * 1000;
  $('show-input').checked = true;
  addLayer('input', null);
  $('drop-hint').hidden = true;
  $('up').value = c.up;
  setUp(c.up);
}

// ------------------------------------------------------------------ camera
/** Sets the camera's up axis ("x", "-z", ...) and moves to that axis' default view. */
function setUp(axis) {
  camera.up.set(...UP[axis]);
  controls.target.set(0, 0, 0);
  makeControls();
  if (!state.cloud) return;
  const c = state.cloud;
  const f = FRONT[axis];
  placeCamera([0, 1, 2].map((a) => c.center[a] + f[a] * VIEW_DISTANCE * c.diag));
  frameView();
}

/** Puts the camera at `v` (cloud coordinates) looking at the orbit target, as an orbit would. */
function placeCamera(v) {
  const c = state.cloud.center;
  state.moving = true;
  camera.position.set(v[0] - c[0], v[1] - c[1], v[2] - c[2]);
  controls.update();
  state.moving = false;
  state.exact = { viewpoint: v.slice(), cameraAt: camera.position.clone() };
  cameraChanged();
  render();
}

/**
 * Frames the cloud from where the camera is: the field of view in which every point in front
 * of the camera lands on the canvas with 5% margins (the CLI's framing).
 */
function frameView() {
  const rel = state.geometry.getAttribute('position').array;
  camera.updateMatrixWorld();
  const e = camera.matrixWorld.elements;
  const right = [e[0], e[1], e[2]], up = [e[4], e[5], e[6]], back = [e[8], e[9], e[10]];
  const p = camera.position;
  let tx = 0, ty = 0;
  for (let i = 0; i < rel.length; i += 3) {
    const dx = rel[i] - p.x, dy = rel[i + 1] - p.y, dz = rel[i + 2] - p.z;
    const z = -(dx * back[0] + dy * back[1] + dz * back[2]);
    if (!(z > 0)) continue;
    tx = Math.max(tx, Math.abs(dx * right[0] + dy * right[1] + dz * right[2]) / z);
    ty = Math.max(ty, Math.abs(dx * up[0] + dy * up[1] + dz * up[2]) / z);
  }
  const w = view.clientWidth, h = Math.max(view.clientHeight, 1);
  const focal = Math.min((0.45 * w) / tx, (0.45 * h) / ty);
  if (Number.isFinite(focal) && focal > 0) {
    camera.fov = Math.min(170, Math.max(1, (2 * Math.atan(h / 2 / focal) * 180) / Math.PI));
    camera.updateProjectionMatrix();
  }
  render();
}

/** The viewpoint of the camera in cloud coordinates (exactly as given while it has not moved). */
function currentViewpoint() {
  if (state.exact && state.exact.cameraAt.equals(camera.position)) return state.exact.viewpoint;
  const c = state.cloud.center;
  return [camera.position.x + c[0], camera.position.y + c[1], camera.position.z + c[2]];
}

/** An orbit, pan or zoom (the page's own camera moves draw once they are done). */
function onControlsChange() {
  if (state.moving) return;
  cameraChanged();
  render();
}

/**
 * A new viewpoint (or new options) for the reductions. The request goes out before the view is
 * redrawn, so the workers start at once. In live mode a full result on screen gives way to the
 * last preview while the camera moves (the view shows previews then): it has 1/factor of the
 * points, so redrawing it at every camera change stays cheap even without a GPU.
 */
function cameraChanged() {
  if (!state.cloud || !state.pool || state.loading) return;
  scheduler.change(currentViewpoint().slice());
  if (LIVE && state.shown && state.shown.stage === 'full' && state.lastPreview) setLayers(state.lastPreview);
}

/** Test hook: moves the camera to `v` = [x, y, z] exactly as an orbit would. */
function moveCamera(v) {
  if (!state.cloud) throw new Error('moveCamera: no cloud is loaded');
  if (!Array.isArray(v) || v.length !== 3 || !v.every((x) => typeof x === 'number' && Number.isFinite(x))) {
    throw new Error(`moveCamera: expected [x, y, z] of finite numbers, got ${JSON.stringify(v)}`);
  }
  placeCamera(v);
}

// ------------------------------------------------------------------ loading
function parseInWorker(name, buffer) {
  return new Promise((resolve, reject) => {
    const w = new Worker(new URL('./parse-worker.js', import.meta.url), { type: 'module' });
    w.onmessage = (ev) => {
      w.terminate();
      if (ev.data.ok) resolve(ev.data); else reject(new Error(ev.data.error));
    };
    w.onerror = (ev) => { ev.preventDefault(); w.terminate(); reject(new Error(`parser failed: ${ev.message}`)); };
    w.postMessage({ name, buffer, parser: params.get('parser') || 'wasm' }, [buffer]);
  });
}

const poolSize = () => Math.max(1, Math.min(Number(params.get('workers')) || navigator.hardwareConcurrency || 2, 8));

/** A pool for full reductions, loading the current cloud (a promise for the load is `pool.loaded`). */
function makeFullPool() {
  const pool = new Pool(poolSize());
  pool.load(state.cloud.positions).catch(() => {}); // errors reach the reduction that awaits it
  return pool;
}

/** The preview subsample's factor for `n` points: `?preview=F`, else 16 doubled until at most PREVIEW_MAX_POINTS remain. */
function previewFactor(n) {
  const f = Number(params.get('preview'));
  if (Number.isInteger(f) && f >= 1) return f;
  let factor = 16;
  while (Math.ceil(n / factor) > PREVIEW_MAX_POINTS) factor *= 2;
  return factor;
}

/** Loads the preview pool with the subsample of `seed` (a decimal string) unless it holds it already. */
async function ensurePreviewSubsample(seed) {
  const n = state.cloud.positions.length / 3;
  if (state.preview && state.preview.seed === seed) return state.previewPool.loaded;
  const factor = previewFactor(n);
  const indices = previewIndices(n, factor, BigInt(seed));
  const sub = new Float64Array(3 * indices.length);
  const pos = state.cloud.positions;
  for (let k = 0; k < indices.length; k++) {
    const i = 3 * indices[k];
    sub[3 * k] = pos[i];
    sub[3 * k + 1] = pos[i + 1];
    sub[3 * k + 2] = pos[i + 2];
  }
  // One worker: the subsample is reduced whole, in one call (pitsil/pool's splitFrom).
  if (!state.previewPool) state.previewPool = new Pool(1);
  state.preview = { factor, seed, indices };
  return state.previewPool.load(sub);
}

function stopPools() {
  for (const p of [state.pool, state.previewPool]) if (p) p.terminate();
  state.pool = null;
  state.previewPool = null;
  state.preview = null;
}

async function loadBuffer(name, buffer) {
  if (state.loading) return;
  state.loading = true;
  scheduler.reset();
  stopPools();
  $('reduce').disabled = true;
  $('download-ply').disabled = true;
  for (const k of ['selected', 'stage', 'viewpoint', 'latencyMs']) delete statusEl.dataset[k];
  setStatus(`Reading ${name} (${fmt(buffer.byteLength)} bytes)…`, 'loading');
  try {
    const c = await parseInWorker(name, buffer);
    const n = c.positions.length / 3;
    if (n < 4) throw new Error(`${name}: only ${n} finite points; a reduction needs at least 4`);
    c.name = name;
    state.cloud = c;
    showCloud(c);
    const t0 = performance.now();
    state.pool = makeFullPool();
    await Promise.all([state.pool.loaded, ensurePreviewSubsample(seedOption())]);
    const dropped = c.dropped ? `, ${fmt(c.dropped)} with non-finite coordinates dropped` : '';
    setStatus(`${name}: ${fmt(n)} points (${c.format}${dropped}), up ${c.up}. Parsed in ${ms(c.ms)}, ` +
      `sent to ${poolSize()} workers in ${ms(performance.now() - t0)}.`, 'loaded');
    showCounts();
    $('reduce').disabled = false;
  } catch (e) {
    state.cloud = null;
    stopPools();
    setStatus(e.message, 'error');
  } finally {
    state.loading = false;
  }
  if (state.cloud) {
    if (params.has('viewpoint')) applyPresetViewpoint(); else cameraChanged();
  }
}

async function loadFile(file) {
  loadBuffer(file.name, await file.arrayBuffer());
}

$('file').addEventListener('change', (ev) => {
  const f = ev.target.files && ev.target.files[0];
  if (f) loadFile(f);
});
view.addEventListener('dragover', (ev) => { ev.preventDefault(); view.classList.add('dragging'); });
view.addEventListener('dragleave', () => view.classList.remove('dragging'));
view.addEventListener('drop', (ev) => {
  ev.preventDefault();
  view.classList.remove('dragging');
  const f = ev.dataTransfer.files && ev.dataTransfer.files[0];
  if (f) loadFile(f);
});

// ------------------------------------------------------------------ options
function numberList(id, label) {
  const s = $(id).value.trim();
  if (s === '') return [];
  return s.split(/[,\s]+/).map((t) => {
    const v = Number(t);
    if (t === '' || !Number.isFinite(v)) throw new Error(`${label}: "${t}" is not a number`);
    return v;
  });
}

function readOptions() {
  const g = $('gamma-v').value.trim();
  let gammaV = null;
  if (g !== '' && g.toLowerCase() !== 'auto') {
    gammaV = Number(g);
    if (!Number.isFinite(gammaV)) throw new Error(`γv: "${g}" is neither "auto" nor a number`);
  }
  const pitE = numberList('pit-e', 'pit e');
  let tones = numberList('tones', 'pit tones');
  const silE = numberList('sil-e', 'silhouette s');
  let silTones = numberList('sil-tones', 'silhouette tones');
  if (tones.length === 0) tones = pitE.map(() => 1);
  if (silTones.length === 0) silTones = silE.map(() => 1);
  const seedText = $('seed').value.trim() || '0';
  if (!/^\d+$/.test(seedText) || BigInt(seedText) >= 1n << 64n) {
    throw new Error(`seed: "${seedText}" is not an integer from 0 to 2^64-1`);
  }
  return { gammaV, pitE, tones, silE, silTones, seed: seedText, range: $('range').checked };
}

function applyParams() {
  const set = (key, id) => { if (params.has(key)) $(id).value = params.get(key); };
  set('gamma_v', 'gamma-v');
  set('pit_e', 'pit-e');
  set('tones', 'tones');
  set('sil_e', 'sil-e');
  set('sil_tones', 'sil-tones');
  set('seed', 'seed');
  if (params.has('range')) $('range').checked = !['0', 'false', 'no'].includes(params.get('range'));
}

/** The seed field, or 0 when it is not a valid seed (readOptions reports that). */
function seedOption() {
  const s = $('seed').value.trim();
  return /^\d+$/.test(s) && BigInt(s) < 1n << 64n ? String(BigInt(s)) : '0';
}

function applyPresetViewpoint() {
  const v = params.get('viewpoint').split(',').map(Number);
  if (v.length !== 3 || !v.every(Number.isFinite)) {
    setStatus(`viewpoint: "${params.get('viewpoint')}" is not X,Y,Z`, 'error');
    return;
  }
  placeCamera(v);
  frameView();
}

// ------------------------------------------------------------------ reduce
/** The selected file indices (the CLI's --indices) of cloud indices `selected`. */
function fileIndices(selected) {
  const fi = state.cloud.fileIndex;
  return fi ? Uint32Array.from(selected, (i) => fi[i]) : selected;
}

async function runFull(request) {
  const options = readOptions();
  const bar = $('progress');
  bar.hidden = false;
  bar.value = 0;
  setActivity(`Computing the full result from (${vpText(request.viewpoint)})…`);
  try {
    state.fullAbort = new AbortController();
    const r = await state.pool.reduce(request.viewpoint, options, {
      signal: state.fullAbort.signal,
      onProgress: (done, total, what) => {
        if (!scheduler.isNewest(request) && LIVE) return;
        bar.max = total;
        bar.value = done;
        setActivity(`Full result from (${vpText(request.viewpoint)}): ${what} (${done}/${total})`);
      },
    });
    r.options = options;
    r.fileSelected = fileIndices(r.selectedIndices);
    return r;
  } finally {
    if (scheduler.fullFor === request || !scheduler.fullFor) { bar.hidden = true; setActivity(''); }
  }
}

/** Stops the full reduction in flight: the pool replaces the workers busy with it. */
function cancelFull() {
  if (state.fullAbort) state.fullAbort.abort();
  state.fullAbort = null;
  $('progress').hidden = true;
}

/** The reduction of the preview subsample, in the cloud's indices. */
async function runPreview(request) {
  const options = readOptions();
  await ensurePreviewSubsample(String(BigInt(options.seed)));
  const { indices, factor } = state.preview;
  // The pit levels of the subsample read the full cloud's noise, as `pitsil reduce --preview`.
  const { noiseScale } = await state.pool.loaded;
  const n = state.cloud.positions.length / 3;
  const subsampleOf = { noiseScale, factor: n / indices.length };
  const r = await state.previewPool.reduce(request.viewpoint, { ...options, subsampleOf });
  const map = (sub) => {
    const out = new Uint32Array(sub.length);
    for (let k = 0; k < sub.length; k++) out[k] = indices[sub[k]];
    return out;
  };
  r.layerIndices = {
    visible: map(indicesWhere(r.labels, 1)), pits: map(indicesWhere(r.labels, 2)),
    sils: map(indicesWhere(r.labels, 4)), result: map(r.selectedIndices),
  };
  r.factor = factor;
  r.options = options;
  r.fileSelected = fileIndices(r.layerIndices.result);
  return r;
}

function draw(stage, request, r) {
  if (stage === 'full') {
    r.layerIndices = {
      visible: indicesWhere(r.labels, 1), pits: indicesWhere(r.labels, 2),
      sils: indicesWhere(r.labels, 4), result: r.selectedIndices.slice(),
    };
    r.factor = 1;
    r.viewpoint = request.viewpoint;
    state.result = r;
    $('download-ply').disabled = false;
  } else {
    state.lastPreview = r;
  }
  const tDraw = performance.now();
  showResult(r);
  const latencyMs = performance.now() - request.t0;
  const drawMs = performance.now() - tDraw;
  const n = r.layerIndices.result.length;
  state.shown = { stage, viewpoint: request.viewpoint, selected: n, latencyMs, result: r };
  const what = stage === 'full' ? 'Full result' : `Preview (1/${r.factor} of the points)`;
  setStatus(`${what} from (${vpText(request.viewpoint)}): ${fmt(n)} selected` +
    `${stage === 'preview' ? ` (stands for about ${fmt(n * r.factor)})` : ` of ${fmt(state.cloud.positions.length / 3)}`}` +
    `, drawn ${ms(latencyMs)} after the camera change.`, 'done');
  Object.assign(statusEl.dataset, {
    stage, viewpoint: request.viewpoint.join(','), selected: String(n), latencyMs: latencyMs.toFixed(1),
  });
  draws.push({ stage, viewpoint: statusEl.dataset.viewpoint, selected: n, latencyMs, drawMs, t: performance.now(), timings: r.timings });
  if (draws.length > 1000) draws.splice(0, draws.length - 1000);
}

/**
 * Every result drawn (the last 1000), for tests and benchmarks: { stage, viewpoint, selected,
 * latencyMs, drawMs (of which on this thread, drawing), t, timings (the pool's) }.
 */
const draws = [];

function fail(stage, request, e) {
  setStatus(`${stage === 'full' ? 'Reduction' : 'Preview'} failed: ${e.message}`, 'error');
}

const scheduler = new LiveScheduler({ runPreview, runFull, cancelFull, draw, fail, restMs: REST_MS, live: LIVE });

function indicesWhere(labels, bit) {
  let n = 0;
  for (let i = 0; i < labels.length; i++) if (labels[i] & bit) n++;
  const out = new Uint32Array(n);
  let k = 0;
  for (let i = 0; i < labels.length; i++) if (labels[i] & bit) out[k++] = i;
  return out;
}

/** Shows the layers of result `r` and its counts, and draws. */
function showResult(r) {
  setLayers(r);
  showCounts(r);
  render();
}

/** Replaces the result layers by those of `r` (drawn at the next render). */
function setLayers(r) {
  clearLayers(['visible', 'pits', 'sils', 'result']);
  for (const name of ['visible', 'pits', 'sils', 'result']) addLayer(name, r.layerIndices[name], r.factor);
  if ($('show-input').checked && !state.shownOnce) {
    // The first result replaces the input cloud in the view; later the toggles decide.
    $('show-input').checked = false;
    $('show-result').checked = true;
  }
  state.shownOnce = true;
  for (const [name, p] of Object.entries(state.layers)) p.visible = $(`show-${name}`).checked;
}

function showCounts(r = null) {
  const rows = [];
  const c = state.cloud;
  const sw = (name) => `<span class="swatch" style="background:#${COLORS[name].toString(16).padStart(6, '0')}"></span>`;
  if (c) rows.push([`${sw('input')}points`, fmt(c.positions.length / 3)]);
  if (r) {
    if (r.factor > 1) rows.push(['preview subsample', `1/${r.factor} (${fmt(state.preview.indices.length)})`]);
    rows.push(['γv', r.gammaV.toPrecision(4)]);
    rows.push([`${sw('visible')}visible (V)`, fmt(r.visibleCount)]);
    r.pitCounts.forEach((n, j) => rows.push([`${sw('pits')}pit level ${j + 1} (kept)`, `${fmt(n)} (${fmt(r.pitKept[j])})`]));
    r.silCounts.forEach((n, j) => rows.push([`${sw('sils')}silhouette ${j + 1} (kept)`, `${fmt(n)} (${fmt(r.silKept[j])})`]));
    rows.push([`${sw('result')}selected`, fmt(r.selectedIndices.length)]);
    const t = r.timings;
    if (t.mode === 'split') {
      rows.push(['γv time', ms(t.gammaMs)]);
      rows.push(['direction order time (per worker)', t.viewMs.map(ms).join(', ')]);
      rows.push(['V time (worker 0)', ms(t.visibleMs)]);
      for (const j of t.jobs) rows.push([`${j.name} time (worker ${j.worker})`, ms(j.ms)]);
      rows.push(['combine time', ms(t.combineMs)]);
    } else {
      rows.push(['reduction time (one worker)', ms(t.reduceMs)]);
    }
    rows.push(['total (wall)', ms(t.wallMs)]);
  }
  const tb = $('counts').tBodies[0];
  tb.innerHTML = '';
  for (const [k, v] of rows) {
    const tr = tb.insertRow();
    tr.insertCell().innerHTML = k;
    tr.insertCell().textContent = v;
  }
}

$('reduce').addEventListener('click', () => {
  if (!state.cloud || !state.pool || state.loading) return;
  if (!LIVE) scheduler.change(currentViewpoint().slice());
  scheduler.fullNow();
});
$('frame').addEventListener('click', () => { if (state.cloud) frameView(); });
$('up').addEventListener('change', () => { if (state.cloud) setUp($('up').value); });
for (const id of ['gamma-v', 'pit-e', 'tones', 'sil-e', 'sil-tones', 'seed', 'range']) {
  $(id).addEventListener('change', cameraChanged);
}
for (const name of LAYERS) {
  $(`show-${name}`).addEventListener('change', (ev) => {
    if (state.layers[name]) state.layers[name].visible = ev.target.checked;
    render();
  });
}
$('point-size').addEventListener('input', render);

// ------------------------------------------------------------------ downloads
function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}
const baseName = () => (state.cloud ? state.cloud.name.replace(/\.[^.]*$/, '') : 'view');
$('download-ply').addEventListener('click', () => {
  const r = state.result;
  if (!r) return;
  const vp = r.viewpoint.join(',');
  const bytes = writePly(state.cloud.positions, r.selectedIndices, `pitsil reduce from viewpoint ${vp} seed ${r.options.seed}`);
  download(new Blob([bytes], { type: 'application/octet-stream' }), `${baseName()}-reduced.ply`);
});
$('download-png').addEventListener('click', () => {
  render();
  renderer.domElement.toBlob((b) => download(b, `${baseName()}-view.png`), 'image/png');
});

// ------------------------------------------------------------------ start
/** Fills the option fields with the core's defaults (so the page follows the CLI's defaults). */
async function applyDefaults() {
  await init();
  const o = defaultOptions();
  $('gamma-v').value = String(o.gammaV);
  $('pit-e').value = o.pitE.join(',');
  $('tones').value = o.tones.join(',');
  $('sil-e').value = o.silE.join(',');
  $('sil-tones').value = o.silTones.join(',');
}

window.pitsil = { state, loadBuffer, moveCamera, draws, live: LIVE, runReduce: () => $('reduce').click() };
makeControls();
resize();
$('live-mode').textContent = LIVE ? 'Live: the view follows the camera (preview, then the full result when it rests).' : 'Live mode off (?live=0): reduce with the button.';
try {
  await applyDefaults();
} catch (e) {
  setStatus(`Could not load the WebAssembly module: ${e.message}`, 'error');
}
applyParams();
if (params.has('file')) {
  const url = params.get('file');
  const name = decodeURIComponent(url.split('/').pop().split('?')[0]) || 'cloud';
  setStatus(`Fetching ${name}…`, 'loading');
  fetch(url)
    .then((res) => {
      if (!res.ok) throw new Error(`could not fetch ${url}: HTTP ${res.status}`);
      return res.arrayBuffer();
    })
    .then(async (buf) => {
      await loadBuffer(name, buf);
      if (params.get('run') === '1' && state.cloud) $('reduce').click();
    })
    .catch((e) => setStatus(e.message, 'error'));
}
