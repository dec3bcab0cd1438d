// Screenshots of the demo's view for a file and viewpoint, after the full result (live mode),
// and of a preview: to compare the on-screen picture with the CLI's `--render`.
// Usage: node web-demo/bench/shot.mjs DATA_DIR FILE X,Y,Z OUT_PREFIX [WIDTHxHEIGHT]
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { moveAndSettle, waitLoaded } from './live_probe.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const [dataDir, file, vp, prefix, size = '1324x1024'] = process.argv.slice(2);
const [width, height] = size.split('x').map(Number);
const server = spawn(process.execPath, [path.join(here, '../test/serve.mjs'), path.join(here, '../dist'), dataDir],
  { stdio: ['ignore', 'pipe', 'inherit'] });
const port = await new Promise((res) => server.stdout.on('data', (b) => { const m = /listening (\d+)/.exec(String(b)); if (m) res(Number(m[1])); }));
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'],
});
try {
  const page = await browser.newPage({ viewport: { width, height } });
  page.on('console', (m) => console.log(`[page] ${m.text()}`));
  await page.goto(`http://127.0.0.1:${port}/?file=/data/${file}&viewpoint=${vp}`);
  await waitLoaded(page, 60000);
  const v = vp.split(',').map(Number);
  await page.waitForFunction((k) => window.pitsil.draws.some((d) => d.stage === 'full' && d.viewpoint === k), v.join(','), { timeout: 60000 });
  await page.locator('#view').screenshot({ path: `${prefix}-full.png` });
  // A preview: hold the full result back by moving on, and shoot the preview of a nearby view.
  const w = [v[0] * 1.0001, v[1], v[2]];
  const since = await page.evaluate(() => window.pitsil.draws.length);
  await page.evaluate((x) => window.pitsil.moveCamera(x), w);
  await page.waitForFunction(([k, n]) => window.pitsil.draws.slice(n).some((d) => d.stage === 'preview' && d.viewpoint === k), [w.join(','), since], { timeout: 60000 });
  await page.locator('#view').screenshot({ path: `${prefix}-preview.png` });
  console.log(await page.$eval('#status', (s) => s.textContent));
  await moveAndSettle(page, v, 60000);
} finally {
  await browser.close();
  server.kill('SIGTERM');
}
