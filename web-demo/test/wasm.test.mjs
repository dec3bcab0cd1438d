// Node tests of the wasm bindings and the npm package as the demo serves it (dist/vendor/pitsil,
// built by build.sh), and of the JS reader (parse.js). Run: node --test web-demo/test/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { init, hpr, hull, readCloud } from '../dist/vendor/pitsil/node.js';
// The bindings under the package's API (the same wasm instance): the pieces the pool runs.
import { Cloud, Options, jobCount, jobName } from '../dist/vendor/pitsil/pitsil.js';
import { parseCloud, writePly } from '../src/parse.js';

const here = path.dirname(fileURLToPath(import.meta.url));
await init();
const root = path.resolve(here, '../..');
const shared = process.env.PITSIL_DATA || path.resolve(root, '../shared/data');

/** A bumpy sphere (deterministic). */
function sphere(n) {
  const p = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    const t = i * 2.399963, z = 1 - (2 * (i + 0.5)) / n;
    const r = Math.sqrt(1 - z * z) * (1 + 0.05 * Math.sin(7 * t));
    p.set([r * Math.cos(t), r * Math.sin(t), z], 3 * i);
  }
  return p;
}

test('options: errors carry the core messages', () => {
  const o = new Options();
  assert.throws(() => o.setPitLevels(new Float64Array([0.1, 0.2]), new Float64Array([1])), /2 pit divisors but 1 tones/);
  o.setGammaV(0.5);
  assert.throws(() => o.validate(), /gamma-v must be a finite number < 0/);
  o.setGammaV(undefined);
  o.validate();
  o.setSilLevels(new Float64Array([2]), new Float64Array([1]));
  assert.throws(() => o.validate(), /silhouette level 1 has divisor 2/);
  o.free();
});

test('cloud: interleaved positions from Float64Array and Float32Array', () => {
  assert.throws(() => Cloud.fromF64(new Float64Array(4)), /not a multiple of 3/);
  const c = Cloud.fromF32(new Float32Array([1, 2, 3, 4, 5, 6]));
  assert.equal(c.length, 2);
  c.free();
});

test('split pipeline (γv, view, V, jobs, combine) equals reduce', () => {
  const pts = sphere(4000);
  const o = new Options();
  o.setSeed(5n);
  const c = Cloud.fromF64(pts);
  const vp = [0.2, 0.1, 4];
  const whole = c.reduce(...vp, o);
  const g = c.resolveGamma(...vp, o);
  assert.equal(g, whole.gammaV);
  c.prepareView(...vp);
  const visible = c.visibleSet(...vp, g, o);
  assert.deepEqual(visible, Uint32Array.from(Array.from(whole.visible).flatMap((b, i) => (b ? [i] : []))));
  const n = jobCount(o);
  assert.equal(n, 6);
  assert.equal(jobName(o, 0), 'pit 1');
  assert.equal(jobName(o, 5), 'silhouette 3');
  // Each job in a cloud of its own, as in another worker; the pit jobs do not read V.
  const sets = [];
  for (let k = 0; k < n; k++) sets.push(Cloud.fromF64(pts).jobSet(...vp, g, k < 3 ? new Uint32Array(0) : visible, o, k));
  const lengths = Uint32Array.from(sets, (s) => s.length);
  const data = new Uint32Array(lengths.reduce((a, b) => a + b, 0));
  let at = 0;
  for (const s of sets) { data.set(s, at); at += s.length; }
  const split = c.combine(o, g, visible, data, lengths);
  assert.deepEqual(split.selectedIndices, whole.selectedIndices);
  assert.deepEqual(split.labels, whole.labels);
  assert.deepEqual(split.pitLevel, whole.pitLevel);
  assert.deepEqual(split.silLevel, whole.silLevel);
  assert.ok(whole.selectedCount > 0 && whole.selectedCount < whole.visibleCount);
  // Packed labels: bit 3 is the selection.
  for (const i of whole.selectedIndices) assert.ok(whole.labels[i] & 8);
  assert.throws(() => c.jobSet(...vp, g, visible, o, 6), /job 6 does not exist/);
  assert.throws(() => c.jobSet(...vp, g, Uint32Array.of(4000), o, 3), /index 4000/);
  assert.throws(() => c.prepareView(NaN, 0, 0), /viewpoint/);
  assert.throws(() => c.combine(o, g, visible, data, lengths.subarray(1)), new RegExp(`the set lengths add up to \\d+, but ${data.length} indices`));
  assert.throws(() => c.combine(o, g, visible, data.subarray(0, lengths[0]), lengths.subarray(0, 1)), /1 job sets given/);
});

test('visible (HPR) and hull vertices', () => {
  // Cube corners plus interior points: the hull's vertices are the 8 corners.
  const p = [];
  for (let i = 0; i < 8; i++) p.push(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  for (let i = 0; i < 50; i++) p.push(0.1 + 0.8 * ((i * 0.618) % 1), 0.1 + 0.8 * ((i * 0.414) % 1), 0.1 + 0.8 * ((i * 0.732) % 1));
  assert.deepEqual(Array.from(hull(new Float64Array(p))), [0, 1, 2, 3, 4, 5, 6, 7]);
  // Two points on one ray from the viewpoint: only the nearer one is visible.
  const xyz = new Float64Array([1, 0, 0, 2, 0, 0, 1.5, 1, 0, 1.5, -1, 0.3, 1.5, 0, 1]);
  const v = Array.from(hpr(xyz, [0, 0, 0], { gamma: -0.1 }));
  assert.ok(v.includes(0) && !v.includes(1), `visible: ${v}`);
  assert.throws(() => hpr(xyz, [10, 0.5, 0.5], { gamma: 0.5 }), /HPR needs gamma < 0/);
  assert.throws(() => hull(new Float64Array([0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0])), /./);
});

test('readCloud: the CLI readers, with their messages', () => {
  const ply = 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty double z\nend_header\n0.1 2 0.1\n4 nan 6\n7 8 9\n';
  const c = readCloud('t.ply', new TextEncoder().encode(ply));
  assert.equal(c.records, 3);
  assert.equal(c.count, 2);
  assert.equal(c.format, 'ply');
  assert.equal(c.positions[0], Math.fround(0.1));
  assert.equal(c.positions[2], 0.1);
  assert.deepEqual(Array.from(c.positions.subarray(3)), [7, 8, 9]);
  // The record with a NaN is dropped, as the CLI and the JS reader do.
  assert.deepEqual(Array.from(c.fileIndices), [0, 2]);
  assert.deepEqual(Array.from(parseCloud('t.ply', new TextEncoder().encode(ply)).fileIndex), [0, 2]);
  assert.throws(() => readCloud('bad.ply', new TextEncoder().encode('ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n')), /bad\.ply/);
  assert.throws(() => readCloud('x.las', new Uint8Array([1, 2])), /las/i);
});

/** The file index of each point of a parseCloud result (null there when no record was dropped). */
function fileIndices(c) {
  return c.fileIndex || Uint32Array.from({ length: c.positions.length / 3 }, (_, i) => i);
}

/** A binary PLY with a face element before the vertices and mixed property types. */
function binaryPly(le) {
  const n = 5;
  const head = `ply\nformat binary_${le ? 'little' : 'big'}_endian 1.0\ncomment test\n` +
    'element face 2\nproperty list uchar int vertex_indices\n' +
    `element vertex ${n}\nproperty uchar red\nproperty float x\nproperty short y\nproperty double z\n` +
    'property list ushort uint ring\nelement extra 1\nproperty int q\nend_header\n';
  const h = new TextEncoder().encode(head);
  const buf = new Uint8Array(h.length + 2 * 13 + n * (1 + 4 + 2 + 8 + 2 + 4 * 2) + 4);
  buf.set(h);
  const dv = new DataView(buf.buffer);
  let o = h.length;
  for (let f = 0; f < 2; f++) {
    dv.setUint8(o, 3); o += 1;
    for (let k = 0; k < 3; k++) { dv.setInt32(o, k, le); o += 4; }
  }
  for (let i = 0; i < n; i++) {
    dv.setUint8(o, i); o += 1;
    dv.setFloat32(o, i === 3 ? NaN : 0.1 * i + 0.3, le); o += 4;
    dv.setInt16(o, -100 * i, le); o += 2;
    dv.setFloat64(o, Math.PI * i, le); o += 8;
    dv.setUint16(o, 2, le); o += 2;
    dv.setUint32(o, 7, le); o += 4;
    dv.setUint32(o, 8, le); o += 4;
  }
  dv.setInt32(o, 42, le);
  return buf;
}

test('JS reader equals the wasm (CLI) reader on binary LE/BE PLY with mixed types', () => {
  for (const le of [true, false]) {
    const b = binaryPly(le);
    const js = parseCloud('b.ply', b);
    const w = readCloud('b.ply', b);
    assert.deepEqual(js.positions, w.positions);
    assert.deepEqual(fileIndices(js), w.fileIndices);
    assert.deepEqual(Array.from(js.fileIndex), [0, 1, 2, 4]);
    assert.equal(js.positions[4], -100);
  }
});

test('JS reader: messages for bad files', () => {
  const enc = (s) => new TextEncoder().encode(s);
  assert.throws(() => parseCloud('a.ply', enc('ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n')), /no y, z property/);
  assert.throws(() => parseCloud('a.ply', enc('ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n')), /ends early/);
  assert.throws(() => parseCloud('a.ply', enc('ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 zz\n')), /"zz" is not a valid z value/);
  assert.throws(() => parseCloud('a.xyz', enc('1 2 3\n4 5\n')), /line 2/);
  assert.throws(() => parseCloud('a.ply', enc('hello')), /not a PLY file/);
  assert.throws(() => parseCloud('a.ply', new Uint8Array()), /empty/);
});

test('writePly writes a binary little-endian double PLY of the chosen points', () => {
  const out = writePly(new Float64Array([1, 2, 3, 4, 5, 6]), [1], 'x');
  const back = parseCloud('o.ply', out);
  assert.deepEqual(Array.from(back.positions), [4, 5, 6]);
});

// Real files, when ../shared/data is there: the JS reader gives the CLI reader's coordinates.
const realFiles = ['stanford_bun_zipper.ply', 'cyberware_horse.ply', 'open3d_frag_115.ply',
  'stanford_bun000_rangegrid.ply', 'pmp_armadillo_low.xyz', 'pdal_data.xyz',
  'extra/elephant.ply', 'extra/igea.ply', 'extra/armadillo.ply', 'extra/maxplanck.ply'];
for (const f of realFiles) {
  const p = path.join(shared, f);
  // Missing data skips with a message, but fails under CI=true (a CI run must test the data).
  const missing = !fs.existsSync(p) && process.env.CI !== 'true';
  test(`JS reader equals the CLI reader on ${f}`, { skip: missing && `skipped: shared data missing at ${p}` }, () => {
    assert.ok(fs.existsSync(p), `shared data missing at ${p} (CI=true: tests that need it fail)`);
    const bytes = fs.readFileSync(p);
    const js = parseCloud(f, bytes);
    const w = readCloud(f, bytes);
    assert.equal(js.total, w.records);
    assert.deepEqual(fileIndices(js), w.fileIndices);
    assert.ok(js.positions.length === w.positions.length && js.positions.every((v, i) => Object.is(v, w.positions[i])), 'coordinates differ');
  });
}
