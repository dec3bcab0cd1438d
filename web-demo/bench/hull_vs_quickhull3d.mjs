// Speed of the wasm hull against the npm package quickhull3d on the "thin shell": 500,000
// points uniform in [1,3]^3, each p mapped to p·‖p‖^(γ−1) with γ = −1e−5 (what HPR feeds its
// hull), plus the origin. Both run in this Node process on the same points; prints the median
// of 3 runs of each and whether quickhull3d's vertex set equals ours.
// Usage: node web-demo/bench/hull_vs_quickhull3d.mjs [N]   (after bash web-demo/build.sh)
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
// The package's bundled ES module (its dist/index.js uses extensionless imports that Node rejects).
import qh from 'quickhull3d/dist/quickhull3d.js';
import { init, hull as hullVertices } from '../dist/vendor/pitsil/node.js';

const here = path.dirname(fileURLToPath(import.meta.url));
await init();

const N = Number(process.argv[2] || 500000);
const GAMMA = -1e-5;
const RUNS = 3;

// SplitMix32-style generator: deterministic across runs and machines.
let state = 0x9e3779b9;
function rand() {
  state = (state + 0x9e3779b9) | 0;
  let z = state;
  z = Math.imul(z ^ (z >>> 16), 0x85ebca6b);
  z = Math.imul(z ^ (z >>> 13), 0xc2b2ae35);
  z ^= z >>> 16;
  return (z >>> 0) / 4294967296;
}

const flat = new Float64Array(3 * (N + 1));
for (let i = 0; i < N; i++) {
  const x = 1 + 2 * rand(), y = 1 + 2 * rand(), z = 1 + 2 * rand();
  const r = Math.hypot(x, y, z);
  const s = Math.exp((GAMMA - 1) * Math.log(r)); // ‖p‖^(γ−1)
  flat[3 * i] = x * s; flat[3 * i + 1] = y * s; flat[3 * i + 2] = z * s;
}
// The origin (the viewpoint) is the last point; flat is zero-filled there.
const nested = [];
for (let i = 0; i <= N; i++) nested.push([flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]]);

const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];

function time(fn) {
  const t = [];
  let out;
  for (let k = 0; k < RUNS; k++) {
    const t0 = performance.now();
    out = fn();
    t.push(performance.now() - t0);
  }
  return { ms: median(t), all: t, out };
}

const ours = time(() => hullVertices(flat));
const theirs = time(() => {
  const faces = qh(nested, { skipTriangulation: true });
  const v = new Set();
  for (const f of faces) for (const i of f) v.add(i);
  return Uint32Array.from([...v].sort((a, b) => a - b));
});

const a = ours.out, b = theirs.out;
const same = a.length === b.length && a.every((v, i) => v === b[i]);
const setA = new Set(a);
const onlyTheirs = Array.from(b).filter((v) => !setA.has(v)).length;
const setB = new Set(b);
const onlyOurs = Array.from(a).filter((v) => !setB.has(v)).length;
const fmt = (t) => `${t.ms.toFixed(0)} ms (runs: ${t.all.map((x) => x.toFixed(0)).join(', ')})`;
console.log(`points: ${N} + origin, gamma ${GAMMA}, node ${process.version}`);
console.log(`pitsil-wasm hullVertices: ${fmt(ours)}, ${a.length} vertices`);
console.log(`quickhull3d ${JSON.parse(fs.readFileSync(path.join(here, '../node_modules/quickhull3d/package.json'))).version}: ${fmt(theirs)}, ${b.length} vertices`);
console.log(`speed-up: ${(theirs.ms / ours.ms).toFixed(1)}x`);
console.log(`same vertex set: ${same ? 'yes' : `no (${onlyOurs} only in ours, ${onlyTheirs} only in quickhull3d's)`}`);
