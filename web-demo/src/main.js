// The demo page: load a cloud (parse worker), show it with three.js, reduce it from the camera
// position in a pool of wasm workers (pitsil/pool), and show, count and download the result.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Pool } from 'pitsil/pool';
import { writePly } from './parse.js';
import { init, defaultOptions } from 'pitsil';

const $ = (id) => document.getElementById(id);
const statusEl = $('status');
const params = new URLSearchParams(location.search);

const COLORS = {
  input: 0x9a9a9a, visible: 0x6fa8dc, pits: 0xd9534f, sils: 0x2e9e4f, result: 0x111111,
};

// ------------------------------------------------------------------ view
const view = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(0xffffff, 1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1000);
camera.position.set(0, 0, 3);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = false;
controls.screenSpacePanning = true;

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  render();
}
function render() { renderer.render(scene, camera); }
controls.addEventListener('change', render);
window.addEventListener('resize', resize);

// ------------------------------------------------------------------ state
const state = {
  cloud: null, // { name, positions (Float64Array), fileIndex, total, dropped, center: [x,y,z] }
  geometry: null,
  layers: {}, // name -> THREE.Points
  result: null,
  pool: null,
  preset: null, // { viewpoint: [x,y,z], cameraAt: THREE.Vector3 }: exact viewpoint from the URL
  busy: false,
};

function setStatus(text, kind = 'info') {
  statusEl.textContent = text;
  statusEl.classList.toggle('error', kind === 'error');
  statusEl.dataset.state = kind;
  if (kind === 'error') statusEl.dataset.error = text; else delete statusEl.dataset.error;
}

function fmt(n) { return Number(n).toLocaleString('en-US'); }
function ms(t) { return `${t < 10 ? t.toFixed(1) : Math.round(t)} ms`; }

function material(color, size) {
  return new THREE.PointsMaterial({ color, size, sizeAttenuation: false });
}

function clearScene() {
  for (const p of Object.values(state.layers)) {
    scene.remove(p);
    if (p.geometry !== state.geometry) p.geometry.dispose();
    p.material.dispose();
  }
  state.layers = {};
  if (state.geometry) state.geometry.dispose();
  state.geometry = null;
}

function addLayer(name, indices) {
  const size = Number($('point-size').value);
  let g = state.geometry;
  if (indices) {
    g = new THREE.BufferGeometry();
    g.setAttribute('position', state.geometry.getAttribute('position'));
    g.setIndex(new THREE.BufferAttribute(indices, 1));
    g.boundingSphere = state.geometry.boundingSphere;
  }
  const pts = new THREE.Points(g, material(COLORS[name], size));
  pts.renderOrder = { input: 0, visible: 1, pits: 2, sils: 3, result: 4 }[name];
  pts.visible = $(`show-${name}`).checked;
  scene.add(pts);
  state.layers[name] = pts;
}

function showCloud(c) {
  clearScene();
  state.result = null;
  const n = c.positions.length / 3;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < n; i++) {
    for (let a = 0; a < 3; a++) {
      const v = c.positions[3 * i + a];
      if (v < lo[a]) lo[a] = v;
      if (v > hi[a]) hi[a] = v;
    }
  }
  // Render relative to the box centre (float32 on the GPU); the viewpoint adds it back in float64.
  c.center = [0, 1, 2].map((a) => (lo[a] + hi[a]) / 2);
  const rel = new Float32Array(3 * n);
  for (let i = 0; i < 3 * n; i++) rel[i] = c.positions[i] - c.center[i % 3];
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(rel, 3));
  g.computeBoundingSphere();
  state.geometry = g;
  const r = Math.max(g.boundingSphere.radius, 1e-9);
  camera.near = r / 1000;
  camera.far = r * 1000;
  camera.position.set(0, 0, r * 2.6);
  controls.target.set(0, 0, 0);
  camera.updateProjectionMatrix();
  controls.update();
  $('show-input').checked = true;
  addLayer('input', null);
  $('drop-hint').hidden = true;
  render();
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

async function loadBuffer(name, buffer) {
  if (state.busy) return;
  state.busy = true;
  $('reduce').disabled = true;
  $('download-ply').disabled = true;
  delete statusEl.dataset.selected;
  setStatus(`Reading ${name} (${fmt(buffer.byteLength)} bytes)…`, 'loading');
  try {
    const c = await parseInWorker(name, buffer);
    const n = c.positions.length / 3;
    if (n < 4) throw new Error(`${name}: only ${n} finite points; a reduction needs at least 4`);
    c.name = name;
    state.cloud = c;
    showCloud(c);
    if (state.pool) state.pool.terminate();
    const wanted = Number(params.get('workers')) || navigator.hardwareConcurrency || 2;
    const size = Math.max(1, Math.min(wanted, 8));
    state.pool = new Pool(size);
    const t0 = performance.now();
    await state.pool.load(c.positions);
    const dropped = c.dropped ? `, ${fmt(c.dropped)} with non-finite coordinates dropped` : '';
    setStatus(`${name}: ${fmt(n)} points (${c.format}${dropped}). Parsed in ${ms(c.ms)}, ` +
      `sent to ${size} workers in ${ms(performance.now() - t0)}.`, 'loaded');
    showCounts();
    applyPresetViewpoint();
    $('reduce').disabled = false;
  } catch (e) {
    state.cloud = null;
    setStatus(e.message, 'error');
  } finally {
    state.busy = false;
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

function applyPresetViewpoint() {
  if (!params.has('viewpoint') || !state.cloud) return;
  const v = params.get('viewpoint').split(',').map(Number);
  if (v.length !== 3 || !v.every(Number.isFinite)) {
    setStatus(`viewpoint: "${params.get('viewpoint')}" is not X,Y,Z`, 'error');
    return;
  }
  const c = state.cloud.center;
  camera.position.set(v[0] - c[0], v[1] - c[1], v[2] - c[2]);
  controls.update();
  render();
  // Reducing before the camera moves uses these exact coordinates (no float round trip).
  state.preset = { viewpoint: v, cameraAt: camera.position.clone() };
}

function currentViewpoint() {
  if (state.preset && state.preset.cameraAt.equals(camera.position)) return state.preset.viewpoint;
  const c = state.cloud.center;
  return [camera.position.x + c[0], camera.position.y + c[1], camera.position.z + c[2]];
}

// ------------------------------------------------------------------ reduce
async function runReduce() {
  if (!state.cloud || state.busy) return;
  let options;
  try { options = readOptions(); } catch (e) { setStatus(e.message, 'error'); return; }
  const viewpoint = currentViewpoint();
  state.busy = true;
  $('reduce').disabled = true;
  delete statusEl.dataset.selected;
  const bar = $('progress');
  bar.hidden = false;
  bar.value = 0;
  const vpText = viewpoint.map((x) => +x.toPrecision(7)).join(', ');
  setStatus(`Reducing from (${vpText})…`, 'running');
  try {
    const r = await state.pool.reduce(viewpoint, options, (done, total, what) => {
      bar.max = total;
      bar.value = done;
      setStatus(`Reducing from (${vpText}): ${what} (${done}/${total})`, 'running');
    });
    r.viewpoint = viewpoint;
    r.options = options;
    // Selected indices in file positions (the CLI's --indices), for downloads and tests.
    const fi = state.cloud.fileIndex;
    r.fileSelected = fi ? Uint32Array.from(r.selectedIndices, (i) => fi[i]) : r.selectedIndices;
    state.result = r;
    showResult(r);
    setStatus(`Selected ${fmt(r.selectedIndices.length)} of ${fmt(state.cloud.positions.length / 3)} points ` +
      `from (${vpText}) in ${ms(r.timings.wallMs)}.`, 'done');
    statusEl.dataset.selected = String(r.selectedIndices.length);
    $('download-ply').disabled = false;
  } catch (e) {
    setStatus(`Reduction failed: ${e.message}`, 'error');
  } finally {
    bar.hidden = true;
    state.busy = false;
    $('reduce').disabled = false;
  }
}

function indicesWhere(labels, bit) {
  let n = 0;
  for (let i = 0; i < labels.length; i++) if (labels[i] & bit) n++;
  const out = new Uint32Array(n);
  let k = 0;
  for (let i = 0; i < labels.length; i++) if (labels[i] & bit) out[k++] = i;
  return out;
}

function showResult(r) {
  for (const name of ['visible', 'pits', 'sils', 'result']) {
    const p = state.layers[name];
    if (p) { scene.remove(p); p.geometry.dispose(); p.material.dispose(); delete state.layers[name]; }
  }
  // Label bits (see crates/wasm): 1 visible, 2 pit, 4 silhouette, 8 selected.
  addLayer('visible', indicesWhere(r.labels, 1));
  addLayer('pits', indicesWhere(r.labels, 2));
  addLayer('sils', indicesWhere(r.labels, 4));
  addLayer('result', r.selectedIndices.slice());
  $('show-input').checked = false;
  $('show-result').checked = true;
  for (const [name, p] of Object.entries(state.layers)) p.visible = $(`show-${name}`).checked;
  showCounts();
  render();
}

function showCounts() {
  const rows = [];
  const c = state.cloud;
  const sw = (name) => `<span class="swatch" style="background:#${COLORS[name].toString(16).padStart(6, '0')}"></span>`;
  if (c) rows.push([`${sw('input')}points`, fmt(c.positions.length / 3)]);
  const r = state.result;
  if (r) {
    rows.push(['γv', r.gammaV.toPrecision(4)]);
    rows.push([`${sw('visible')}visible (V)`, fmt(r.visibleCount)]);
    r.pitCounts.forEach((n, j) => rows.push([`${sw('pits')}pit level ${j + 1} (kept)`, `${fmt(n)} (${fmt(r.pitKept[j])})`]));
    r.silCounts.forEach((n, j) => rows.push([`${sw('sils')}silhouette ${j + 1} (kept)`, `${fmt(n)} (${fmt(r.silKept[j])})`]));
    rows.push([`${sw('result')}selected`, fmt(r.selectedIndices.length)]);
    rows.push(['V time', ms(r.timings.visibleMs)]);
    for (const j of r.timings.jobs) rows.push([`${j.name} time (worker ${j.worker})`, ms(j.ms)]);
    rows.push(['combine time', ms(r.timings.combineMs)]);
    rows.push(['total (wall)', ms(r.timings.wallMs)]);
  }
  const tb = $('counts').tBodies[0];
  tb.innerHTML = '';
  for (const [k, v] of rows) {
    const tr = tb.insertRow();
    tr.insertCell().innerHTML = k;
    tr.insertCell().textContent = v;
  }
}

$('reduce').addEventListener('click', runReduce);
for (const name of ['input', 'visible', 'pits', 'sils', 'result']) {
  $(`show-${name}`).addEventListener('change', (ev) => {
    if (state.layers[name]) state.layers[name].visible = ev.target.checked;
    render();
  });
}
$('point-size').addEventListener('input', () => {
  const s = Number($('point-size').value);
  for (const [name, p] of Object.entries(state.layers)) p.material.size = s;
  render();
});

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

window.pitsil = { state, runReduce, loadBuffer };
resize();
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
      if (params.get('run') === '1' && state.cloud) runReduce();
    })
    .catch((e) => setStatus(e.message, 'error'));
}
