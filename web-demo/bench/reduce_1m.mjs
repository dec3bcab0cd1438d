// A 1M-point reduction in headless Chromium (the demo page, levels in a worker pool) against
// the native CLI on one thread (RAYON_NUM_THREADS=1 pitsil reduce). Same file, viewpoint, seed.
// Usage: node web-demo/bench/reduce_1m.mjs PITSIL_BIN [N]   (after bash web-demo/build.sh)
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const [pitsil, nArg] = process.argv.slice(2);
const N = Number(nArg || 1000000);
const out = path.join(here, 'out');
fs.mkdirSync(out, { recursive: true });
const file = `bumpy_sphere_${N}.ply`;
const VIEWPOINT = '0.3,0.4,3.5';
const SEED = '42';

// A bumpy sphere (Fibonacci spiral with three bump frequencies), binary little-endian float32.
if (!fs.existsSync(path.join(out, file))) {
  const head = Buffer.from(`ply\nformat binary_little_endian 1.0\nelement vertex ${N}\nproperty float x\nproperty float y\nproperty float z\nend_header\n`);
  const body = new DataView(new ArrayBuffer(12 * N));
  for (let i = 0; i < N; i++) {
    const t = i * 2.399963229728653, z = 1 - (2 * (i + 0.5)) / N;
    const rr = Math.sqrt(1 - z * z);
    const x0 = rr * Math.cos(t), y0 = rr * Math.sin(t);
    const bump = 1 + 0.04 * Math.sin(9 * x0) * Math.cos(7 * y0) + 0.02 * Math.sin(23 * z + 3 * x0) + 0.01 * Math.cos(41 * y0);
    body.setFloat32(12 * i, x0 * bump, true);
    body.setFloat32(12 * i + 4, y0 * bump, true);
    body.setFloat32(12 * i + 8, z * bump, true);
  }
  fs.writeFileSync(path.join(out, file), Buffer.concat([head, Buffer.from(body.buffer)]));
}

// Native, one thread: median of 3.
const native = [];
let nativeSelected;
for (let k = 0; k < 3; k++) {
  const t0 = performance.now();
  const r = spawnSync(pitsil, ['reduce', path.join(out, file), `--viewpoint=${VIEWPOINT}`, `--seed=${SEED}`, '-q', '--json',
    '-o', path.join(out, 'native.ply')], { encoding: 'utf8', env: { ...process.env, RAYON_NUM_THREADS: '1' } });
  if (r.status !== 0) throw new Error(r.stderr);
  const j = JSON.parse(r.stdout);
  native.push({ reduce: j.seconds.reduce * 1000, wall: performance.now() - t0 });
  nativeSelected = j.selected;
}
const med = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];

const server = spawn(process.execPath, [path.join(here, '../test/serve.mjs'), path.join(here, '../dist'), out], { stdio: ['ignore', 'pipe', 'inherit'] });
const port = await new Promise((res) => server.stdout.on('data', (b) => { const m = /listening (\d+)/.exec(String(b)); if (m) res(Number(m[1])); }));
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const results = {};
try {
  for (const workers of [1, 2]) {
    const runs = [];
    const page = await browser.newPage();
    await page.goto(`http://127.0.0.1:${port}/?file=/data/${file}&viewpoint=${VIEWPOINT}&seed=${SEED}&workers=${workers}&live=0`);
    await page.waitForFunction(() => !document.getElementById('reduce').disabled, null, { timeout: 300000 });
    for (let k = 0; k < 3; k++) {
      await page.evaluate(() => { delete document.getElementById('status').dataset.selected; });
      await page.click('#reduce');
      await page.waitForFunction(() => document.getElementById('status').hasAttribute('data-selected') ||
        document.getElementById('status').dataset.state === 'error', null, { timeout: 600000 });
      const r = await page.evaluate(() => ({ t: window.pitsil.state.result.timings, n: window.pitsil.state.result.selectedIndices.length, s: document.getElementById('status').textContent }));
      if (r.n !== nativeSelected) throw new Error(`browser selected ${r.n}, native ${nativeSelected}: ${r.s}`);
      runs.push(r.t);
    }
    results[workers] = { wall: med(runs.map((t) => t.wallMs)), mode: runs[0].mode, v: med(runs.map((t) => t.visibleMs ?? NaN)) };
    await page.close();
  }
} finally {
  await browser.close();
  server.kill('SIGTERM');
}
const nat = med(native.map((x) => x.reduce));
console.log(`points: ${N}; viewpoint ${VIEWPOINT}; seed ${SEED}; selected ${nativeSelected} (same in the browser)`);
console.log(`native, RAYON_NUM_THREADS=1: reduce ${nat.toFixed(0)} ms (median of 3; whole command ${med(native.map((x) => x.wall)).toFixed(0)} ms)`);
for (const [w, r] of Object.entries(results)) {
  const how = r.mode === 'split' ? `in pieces, V ${r.v.toFixed(0)} ms` : 'whole in one worker';
  console.log(`chromium, ${w} worker(s): reduce ${r.wall.toFixed(0)} ms (${how}), ${(r.wall / nat).toFixed(2)}x native`);
}
