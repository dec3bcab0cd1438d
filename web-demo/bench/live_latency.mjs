// Live-mode latencies in headless Chromium: for clouds of 100k, 1M and 4M points (the seeded
// noisy surface of surface.mjs), default options, the demo page in live mode; for each of K
// camera moves (moveCamera), the time from the move to the preview drawn and to the full
// result drawn (which includes the 150 ms rest). Prints the medians.
// Usage: node web-demo/bench/live_latency.mjs [N1,N2,...] [K]   (after bash web-demo/build.sh)
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { writeNoisySurface } from './surface.mjs';
import { median, moveAndSettle, orbitViewpoints, waitLoaded } from './live_probe.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const sizes = (process.argv[2] || '100000,1000000,4000000').split(',').map(Number);
const K = Number(process.argv[3] || 5);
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
    const p = [], f = [], wall = [];
    for (const v of orbitViewpoints(K, 0.3)) {
      const r = await moveAndSettle(page, v, 600000);
      p.push(r.preview.latencyMs);
      f.push(r.full.latencyMs);
      wall.push(await page.evaluate(() => window.pitsil.state.result.timings));
    }
    await page.close();
    const row = {
      n, factor, preview: median(p), full: median(f),
      v: median(wall.map((t) => t.visibleMs)), jobs: median(wall.map((t) => Math.max(...t.jobs.map((j) => j.ms)))),
      reduce: median(wall.map((t) => t.wallMs)),
    };
    rows.push(row);
    console.log(`${n} points (preview 1/${factor}): preview ${row.preview.toFixed(0)} ms [${p.map((x) => x.toFixed(0)).join(', ')}], ` +
      `full ${row.full.toFixed(0)} ms [${f.map((x) => x.toFixed(0)).join(', ')}] after the camera change ` +
      `(reduce ${row.reduce.toFixed(0)} ms: V ${row.v.toFixed(0)} ms, slowest level job ${row.jobs.toFixed(0)} ms)`);
  }
} finally {
  await browser.close();
  server.kill('SIGTERM');
}
console.log('\n| points | preview factor | preview (median) | full after the change (median) | of which the reduction | V | slowest level job |');
console.log('|---|---|---|---|---|---|---|');
for (const r of rows) {
  console.log(`| ${r.n.toLocaleString('en-US')} | 1/${r.factor} | ${r.preview.toFixed(0)} ms | ${r.full.toFixed(0)} ms | ${r.reduce.toFixed(0)} ms | ${r.v.toFixed(0)} ms | ${r.jobs.toFixed(0)} ms |`);
}
