// Writes expected.json: what the CLI gives for the bunny (`--indices` of `pitsil reduce`,
// `pitsil visible` and `pitsil hull`), the reference of every check in checks.js.
// Usage: node expected.mjs PITSIL_BINARY CLOUD.ply OUT.json
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const [pitsil, cloud, out] = process.argv.slice(2);
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'pitsil-expected-'));
let n = 0;
/** Runs `pitsil ARGS --indices FILE` and returns the indices (and the --json summary). */
function indices(args) {
  const f = path.join(tmp, `${n++}.txt`);
  const json = JSON.parse(execFileSync(pitsil, [...args, '--indices', f, '--json'], { encoding: 'utf8' }));
  const ids = fs.readFileSync(f, 'utf8').split('\n').filter((l) => l !== '').map(Number);
  return { ids, json };
}
/** The CLI's flags of a reduce options object. */
function flags(o) {
  const a = ['--seed', String(o.seed)];
  if (o.gammaV !== undefined) a.push('--gamma-v', String(o.gammaV));
  for (const [k, f] of [['pitE', '--pit-e'], ['tones', '--tones'], ['silE', '--sil-e'], ['silTones', '--sil-tones']]) {
    if (o[k]) a.push(f, o[k].join(','));
  }
  return a;
}
const cases = [
  { viewpoint: [0.3, 0.4, 0.6], options: { seed: 7 } },
  { viewpoint: [-0.4, 0.1, -0.3], options: { seed: 11, gammaV: -0.0002, pitE: [0.02, 0.005], tones: [1, 0.5], silE: [1, 0.5], silTones: [1, 0.25] } },
];
let points = 0;
for (const c of cases) {
  const { ids, json } = indices(['reduce', cloud, '--viewpoint', c.viewpoint.join(','), ...flags(c.options)]);
  c.indices = ids;
  points = json.finite;
}
const vp = [0.3, 0.4, 0.6];
const radius = 50;
const expected = {
  file: path.basename(cloud),
  points,
  reduce: cases,
  visible: {
    viewpoint: vp,
    radius,
    auto: indices(['visible', cloud, '--viewpoint', vp.join(',')]).ids,
    flip: indices(['visible', cloud, '--viewpoint', vp.join(','), '--radius', String(radius)]).ids,
  },
  hull: indices(['hull', cloud]).ids,
};
fs.writeFileSync(out, JSON.stringify(expected));
fs.rmSync(tmp, { recursive: true });
console.log(`expected.json: ${points} points; reduce ${cases.map((c) => c.indices.length).join(', ')} selected; ` +
  `visible ${expected.visible.auto.length} (auto), ${expected.visible.flip.length} (radius ${radius}); hull ${expected.hull.length}`);
