// Serves the temporary project and runs app.js in headless Chromium (Debian's, driven by
// playwright-core; never a downloaded browser): bundled by esbuild (dist/), bundled by Vite
// (vite-dist/), and through an import map without a bundler (unbundled.html). Prints one line per check and "N passed, M failed" last.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

const root = process.cwd();
const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.json': 'application/json', '.wasm': 'application/wasm' };
const server = http.createServer((req, res) => {
  const p = path.join(root, decodeURIComponent(new URL(req.url, 'http://x').pathname));
  if (!p.startsWith(root) || !fs.existsSync(p) || !fs.statSync(p).isFile()) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { 'content-type': types[path.extname(p)] || 'application/octet-stream' });
  fs.createReadStream(p).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const base = `http://127.0.0.1:${server.address().port}`;

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const results = [];
try {
  for (const page of ['dist/bundled.html', 'vite-dist/index.html', 'unbundled.html']) {
    const tab = await browser.newPage();
    const errors = [];
    tab.on('pageerror', (e) => errors.push(String(e)));
    tab.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    await tab.goto(`${base}/${page}`);
    try {
      await tab.waitForFunction(() => window.testResults, null, { timeout: 240000 });
      results.push(...(await tab.evaluate(() => window.testResults)));
    } catch (e) {
      results.push({ name: `${page}: the page finished`, ok: false, error: `${e.message}\n${errors.join('\n')}` });
    }
    await tab.close();
  }
} finally {
  await browser.close();
  server.close();
}
for (const r of results) console.log(`${r.ok ? 'ok' : 'FAILED'} ${r.name}${r.ok ? '' : `\n${r.error}`}`);
const failed = results.filter((r) => !r.ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
