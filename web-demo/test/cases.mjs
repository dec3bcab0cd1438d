// Prepares the browser test's cases: picks the data files, runs `pitsil reduce` on each with the
// same options the page will get from its query string, and writes CASES.json for browser.mjs.
// Usage: node cases.mjs PITSIL_BIN SHARED_DATA_DIR REPO_DATA_DIR OUT_DIR
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseCloud } from '../src/parse.js';
import { writeNoisySurface } from '../bench/surface.mjs';
import { orbitViewpoints } from '../bench/live_probe.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const [pitsil, sharedDir, repoData, outDir] = process.argv.slice(2);
const dataDir = path.join(outDir, 'data');
fs.rmSync(dataDir, { recursive: true, force: true });
fs.mkdirSync(dataDir, { recursive: true });

/** Makes `file` (from `src`) available under the served data directory. */
function serve(src, file) {
  fs.copyFileSync(src, path.join(dataDir, file));
}

/** A viewpoint in front of the cloud: the box centre moved back along +z by 1.5 diagonals. */
function frontViewpoint(file) {
  const c = parseCloud(file, fs.readFileSync(path.join(dataDir, file)));
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < c.positions.length; i++) {
    lo[i % 3] = Math.min(lo[i % 3], c.positions[i]);
    hi[i % 3] = Math.max(hi[i % 3], c.positions[i]);
  }
  const d = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const m = [0, 1, 2].map((a) => (lo[a] + hi[a]) / 2);
  return [m[0] + 0.2 * d, m[1] + 0.3 * d, m[2] + 1.5 * d].map((v) => +v.toPrecision(6)).join(',');
}

const cases = [];

// Always: a synthetic bumpy sphere (XYZ), so the test runs even without any data folder.
{
  const n = 20000;
  let s = '# x y z\n';
  for (let i = 0; i < n; i++) {
    const t = i * 2.399963, z = 1 - (2 * (i + 0.5)) / n;
    const r = Math.sqrt(1 - z * z) * (1 + 0.05 * Math.sin(7 * t) * Math.cos(5 * z));
    s += `${(r * Math.cos(t)).toFixed(6)} ${(r * Math.sin(t)).toFixed(6)} ${z.toFixed(6)}\n`;
  }
  s += 'nan 0 0\n'; // a non-finite record: dropped, but indices stay file positions
  s += '0.1 0.2 0.3\n';
  fs.writeFileSync(path.join(dataDir, 'synthetic_sphere.xyz'), s);
  cases.push({ name: 'synthetic sphere (XYZ, one NaN record, explicit options)', file: 'synthetic_sphere.xyz',
    query: { live: '0', viewpoint: '0.4,0.3,3', seed: '12345678901234567890', gamma_v: '-1e-4', pit_e: '0.02,0.005', tones: '1,0.5', sil_e: '0.4', sil_tones: '0.75' } });
}

const shared = (f) => path.join(sharedDir, f);
// Without the shared data the cases fall back to the repository's sample, except under CI=true,
// where missing data fails the test (a CI run must test the data it claims to test).
if (!fs.existsSync(shared('stanford_bun_zipper.ply'))) {
  if (process.env.CI === 'true') throw new Error(`shared data missing at ${sharedDir} (CI=true: tests that need it fail)`);
  console.error(`skipped: shared data missing at ${sharedDir} (the repository's sample is used instead)`);
}
if (fs.existsSync(shared('stanford_bun_zipper.ply'))) {
  serve(shared('stanford_bun_zipper.ply'), 'stanford_bun_zipper.ply');
  cases.push({ name: 'stanford_bun_zipper.ply (ASCII PLY, defaults)', file: 'stanford_bun_zipper.ply',
    query: { live: '0', viewpoint: '-0.02,0.11,0.45', seed: '7' }, toggles: true });
  if (fs.existsSync(shared('cyberware_horse.ply'))) {
    serve(shared('cyberware_horse.ply'), 'cyberware_horse.ply');
    cases.push({ name: 'cyberware_horse.ply (binary LE PLY, JS reader, paper γv)', file: 'cyberware_horse.ply',
      query: { live: '0', viewpoint: frontViewpoint('cyberware_horse.ply'), seed: '3', gamma_v: '-1e-5', parser: 'js' } });
  }
  if (fs.existsSync(shared('stanford_bun000_rangegrid.ply'))) {
    serve(shared('stanford_bun000_rangegrid.ply'), 'stanford_bun000_rangegrid.ply');
    cases.push({ name: 'stanford_bun000_rangegrid.ply (range data)', file: 'stanford_bun000_rangegrid.ply',
      query: { live: '0', viewpoint: '0,0.18,1.33', seed: '1', range: '1' } });
  }
} else {
  // No shared data: use the repository's sample, if it has one.
  const sample = fs.existsSync(repoData)
    ? fs.readdirSync(repoData).filter((f) => /\.(ply|xyz)$/i.test(f)).sort()[0] : undefined;
  if (sample) {
    serve(path.join(repoData, sample), sample);
    cases.push({ name: `${sample} (repository sample)`, file: sample,
      query: { live: '0', viewpoint: frontViewpoint(sample), seed: '7' }, toggles: true });
  } else {
    cases[0].toggles = true;
  }
}

const FLAGS = { gamma_v: '--gamma-v', pit_e: '--pit-e', tones: '--tones', sil_e: '--sil-e', sil_tones: '--sil-tones', seed: '--seed' };

/** Runs `pitsil reduce FILE --viewpoint=V` with `extra` flags; returns the --indices file. */
function cliIndices(file, viewpoint, extra, tag) {
  const indices = path.join(outDir, `cli-${tag}.txt`);
  const args = ['reduce', path.join(dataDir, file), `--viewpoint=${viewpoint}`, '-q',
    '-o', path.join(outDir, `cli-${tag}.ply`), '--indices', indices, ...extra];
  const t0 = Date.now();
  const r = spawnSync(pitsil, args, { encoding: 'utf8' });
  if (r.status !== 0) {
    console.error(`pitsil ${args.join(' ')} failed:\n${r.stderr}`);
    process.exit(1);
  }
  console.log(`[cases] pitsil ${args.slice(0, 3).join(' ')} ...: ${fs.readFileSync(indices, 'utf8').split('\n').filter(Boolean).length} selected (${Date.now() - t0} ms)`);
  return indices;
}

for (const [k, c] of cases.entries()) {
  const extra = [];
  for (const [q, flag] of Object.entries(FLAGS)) if (c.query[q] !== undefined) extra.push(`${flag}=${c.query[q]}`);
  if (c.query.range === '1') extra.push('--range');
  c.cliIndices = cliIndices(c.file, c.query.viewpoint, extra, k);
}

// Live mode: a generated 1M-point noisy surface, default options, seed 5; two single moves and
// a run of ten moves 50 ms apart, whose last viewpoint's full result is compared.
const LIVE_N = Number(process.env.PITSIL_LIVE_POINTS || 1000000);
const liveFile = `noisy_surface_${LIVE_N}.ply`;
writeNoisySurface(path.join(dataDir, liveFile), LIVE_N, 5);
const [moveA, moveB] = orbitViewpoints(2, 0.4);
const burst = orbitViewpoints(10, 1.1).map(([x, y, z], i) => [x, y + 0.02 * i, z]);
const live = { file: liveFile, n: LIVE_N, seed: '5', moves: [moveA, moveB], burst, cli: {} };
for (const [tag, v] of [['a', moveA], ['b', moveB], ['burst', burst[burst.length - 1]]]) {
  live.cli[v.join(',')] = cliIndices(liveFile, v.join(','), ['--seed=5'], `live-${tag}`);
}
// The demo's preview factor for LIVE_N points (main.js's previewFactor: 16, doubled until at
// most 32,768 points remain) and the CLI's preview from the first move.
let liveFactor = 16;
while (Math.ceil(LIVE_N / liveFactor) > 32768) liveFactor *= 2;
live.previewFactor = liveFactor;
live.cliPreview = { [moveA.join(',')]: cliIndices(liveFile, moveA.join(','), ['--seed=5', `--preview=${liveFactor}`], 'live-a-preview') };

fs.writeFileSync(path.join(outDir, 'cases.json'), JSON.stringify({
  dist: path.resolve(here, '../dist'), dataDir, screenshot: path.join(outDir, 'screenshot.png'), cases, live,
}, null, 1));
