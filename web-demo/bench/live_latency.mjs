// Live-mode latencies in headless Chromium: for clouds of 100k, 1M and 4M points (the seeded
// noisy surface of surface.mjs), default options, the demo page in live mode; for each of K
// camera moves (moveCamera), the time from the move to the preview drawn and to the full
// result drawn (which includes the 150 ms rest), and where the time went. Prints the medians.
// With the path of the pitsil CLI as third argument, also runs `pitsil reduce` (two threads)
// from each viewpoint right after the browser's full result, checks that it selected the same
// points, and prints its reduction time: the ratio of the two is less sensitive to the load of
// the machine than either time.
// Usage: node web-demo/bench/live_latency.mjs [N1,N2,...] [K] [PITSIL]   (after bash web-demo/build.sh)
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { writeNoisySurface } from './surface.mjs';
import { median, moveAndSettle, orbitViewpoints, waitLoaded } from './live_probe.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const sizes = (process.argv[2] || '100000,1000000,4000000').split(',').map(Number);
const K = Number(process.argv[3] || 5);
const pitsil = process.argv[4];
const SEED = 0; // the page's default seed
const out = path.join(here, 'out');
fs.mkdirSync(out, { recursive: true });

const server = spawn(process.execPath, [path.join(here, '../test/serve.mjs'), path.join(here, '../dist'), out],
  { stdio: ['ignore', 'pipe', 'inherit'] });
const port = await new Promise((res) => server.stdout.on('data', (b) => { const m = /listening (\d+)/.exec(String(b)); if (m) res(Number(m[1])); }));
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const rows = [];
try {
  for (const n of sizes) {
    const file = `noisy_surface_${n}.ply`;
    writeNoisySurface(path.join(out, file), n, 5);
    const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
    await page.goto(`http://127.0.0.1:${port}/?file=/data/${file}`);
    await waitLoaded(page, 600000);
    await page.waitForFunction(() => window.pitsil.draws.some((d) => d.stage === 'full'), null, { timeout: 600000 });
    const factor = await page.evaluate(() => window.pitsil.state.preview.factor);
    const p = [], f = [], native = [];
    for (const v of orbitViewpoints(K, 0.3)) {
      const r = await moveAndSettle(page, v, 600000);
      p.push(r.preview);
      f.push(r.full);
      if (pitsil) {
        const idx = path.join(out, 'live_latency_indices.txt');
        const c = spawnSync(pitsil, ['reduce', path.join(out, file), `--viewpoint=${v.join(',')}`, `--seed=${SEED}`, '-q', '--json',
          '--indices', idx], { encoding: 'utf8' });
        if (c.status !== 0) throw new Error(c.stderr);
        native.push(JSON.parse(c.stdout).seconds.reduce * 1000);
        const want = fs.readFileSync(idx, 'utf8').trim().split(/\s+/).map(Number);
        if (want.length !== r.indices.length || want.some((x, i) => x !== r.indices[i])) {
          throw new Error(`the browser's full result from ${v} differs from pitsil reduce`);
        }
      }
    }
    await page.close();
    const t = (d) => d.timings;
    const med = (xs) => median(xs.filter((x) => x !== undefined));
    const row = {
      n, factor,
      preview: med(p.map((d) => d.latencyMs)),
      previewReduce: med(p.map((d) => t(d).wallMs)),
      previewWorker: med(p.map((d) => t(d).reduceMs ?? t(d).wallMs)),
      previewDraw: med(p.map((d) => d.drawMs)),
      full: med(f.map((d) => d.latencyMs)),
      reduce: med(f.map((d) => t(d).wallMs)),
      fullDraw: med(f.map((d) => d.drawMs)),
      gamma: med(f.map((d) => t(d).gammaMs)),
      view: med(f.map((d) => t(d).viewMs && Math.max(...t(d).viewMs))),
      v: med(f.map((d) => t(d).visibleMs)),
      jobs: med(f.map((d) => t(d).jobs && Math.max(...t(d).jobs.map((j) => j.ms)))),
      pitJobs: med(f.map((d) => t(d).jobs && t(d).jobs.filter((j) => j.name.startsWith('pit')).reduce((a, j) => a + j.ms, 0))),
      silJobs: med(f.map((d) => t(d).jobs && t(d).jobs.filter((j) => !j.name.startsWith('pit')).reduce((a, j) => a + j.ms, 0))),
      combine: med(f.map((d) => t(d).combineMs)),
      native: pitsil ? median(native) : undefined,
    };
    const list = (ds) => ds.map((d) => d.latencyMs.toFixed(0)).join(', ');
    const o = (x) => (x === undefined || Number.isNaN(x) ? '-' : x.toFixed(0));
    console.log(`${n} points (preview 1/${factor}): preview ${o(row.preview)} ms [${list(p)}] ` +
      `(pool ${o(row.previewReduce)} ms, in the worker ${o(row.previewWorker)} ms, drawing ${o(row.previewDraw)} ms); ` +
      `full ${o(row.full)} ms [${list(f)}] after the camera change, of which the 150 ms rest, the pool ${o(row.reduce)} ms ` +
      `(γv ${o(row.gamma)}, direction order ${o(row.view)}, V ${o(row.v)}, pit jobs ${o(row.pitJobs)} in all, ` +
      `silhouette jobs ${o(row.silJobs)} in all, slowest job ${o(row.jobs)}, combine ${o(row.combine)}) and drawing ${o(row.fullDraw)} ms` +
      (pitsil ? `; pitsil reduce (2 threads, same viewpoints, same selection) ${o(row.native)} ms [${native.map((x) => x.toFixed(0)).join(', ')}]: ` +
        `the pool's reduction is ${(row.reduce / row.native).toFixed(2)}x its time` : ''));
    rows.push(row);
  }
} finally {
  await browser.close();
  server.kill('SIGTERM');
}
const o = (x) => (x === undefined || Number.isNaN(x) ? '-' : `${x.toFixed(0)} ms`);
console.log('\n| points | preview factor | preview (median) | its reduction in the worker | full after the change (median) | after the rest | the pool\'s reduction | γv | direction order | V | slowest job | combine | drawing the full result | pitsil reduce, 2 threads |');
console.log('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|');
for (const r of rows) {
  console.log(`| ${r.n.toLocaleString('en-US')} | 1/${r.factor} | ${o(r.preview)} | ${o(r.previewWorker)} | ${o(r.full)} | ${o(r.full - 150)} | ${o(r.reduce)} | ${o(r.gamma)} | ${o(r.view)} | ${o(r.v)} | ${o(r.jobs)} | ${o(r.combine)} | ${o(r.fullDraw)} | ${o(r.native)} |`);
}
