// Browser test of the demo: serves dist/ (and the data directory) on 127.0.0.1, drives Debian's
// Chromium headless with playwright-core, and checks the page against `pitsil reduce`.
//
// Usage: node browser.mjs CASES.json
// CASES.json: { dist, dataDir, screenshot, cases: [{ name, file, query: {...}, cliIndices }] }
// where `file` is relative to dataDir and `cliIndices` is the CLI's --indices output.
// Prints "ok - ..." / "not ok - ..." lines and a last line "N passed, M failed"; exits 1 on
// any failure.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const spec = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
let passed = 0, failed = 0;
const ok = (name) => { passed++; console.log(`ok - ${name}`); };
const notOk = (name, why) => { failed++; console.log(`not ok - ${name}: ${why}`); };

function startServer() {
  return new Promise((resolve, reject) => {
    const child = spawn(process.execPath, [path.join(here, 'serve.mjs'), spec.dist, spec.dataDir], {
      stdio: ['ignore', 'pipe', 'inherit'],
    });
    child.on('error', reject);
    child.stdout.on('data', (b) => {
      const m = /listening (\d+)/.exec(String(b));
      if (m) resolve({ child, port: Number(m[1]) });
    });
    setTimeout(() => reject(new Error('the static server did not start in 10 s')), 10000);
  });
}

function readIndices(file) {
  return fs.readFileSync(file, 'utf8').split(/\s+/).filter((s) => s !== '').map(Number);
}

async function withPage(browser, name, fn) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
  const problems = [];
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') problems.push(`worker console error: ${m.text()}`); }));
  try {
    await fn(page, problems);
  } catch (e) {
    notOk(name, e.message.split('\n')[0]);
  } finally {
    await page.close();
  }
}

/** Waits for a run (or load) to finish: #status gets data-selected, or an error. */
async function waitDone(page, attr, timeoutMs) {
  await page.waitForFunction((a) => {
    const s = document.getElementById('status');
    return s.hasAttribute(a) || s.dataset.state === 'error';
  }, attr, { timeout: timeoutMs });
  return page.evaluate(() => {
    const s = document.getElementById('status');
    return { text: s.textContent, state: s.dataset.state, selected: s.dataset.selected };
  });
}

const { child, port } = await startServer();
const base = `http://127.0.0.1:${port}/`;
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
    '--disable-component-update', '--no-first-run'],
});
try {
  // 1. The empty page: controls present, Reduce disabled until a cloud is loaded.
  await withPage(browser, 'empty page', async (page, problems) => {
    await page.goto(base);
    await page.waitForSelector('#file');
    const disabled = await page.$eval('#reduce', (b) => b.disabled);
    if (!disabled) throw new Error('#reduce is enabled before a cloud is loaded');
    if (problems.length) throw new Error(problems.join('; '));
    ok('empty page: #reduce disabled until a cloud is loaded, no errors');
  });

  // 2. Each case: load from ?file=, click Reduce, compare with the CLI.
  let shot = false;
  for (const c of spec.cases) {
    const name = `${c.name}: same selection as pitsil reduce`;
    await withPage(browser, name, async (page, problems) => {
      const q = new URLSearchParams({ file: `/data/${c.file}`, ...c.query });
      await page.goto(`${base}?${q}`);
      await page.waitForFunction(() => !document.getElementById('reduce').disabled ||
        document.getElementById('status').dataset.state === 'error', null, { timeout: 120000 });
      const loaded = await page.evaluate(() => document.getElementById('status').textContent);
      if (await page.$eval('#reduce', (b) => b.disabled)) throw new Error(`load failed: ${loaded}`);
      const t0 = Date.now();
      await page.click('#reduce');
      const st = await waitDone(page, 'data-selected', 600000);
      const wall = Date.now() - t0;
      if (st.state === 'error') throw new Error(st.text);
      const got = await page.evaluate(() => Array.from(window.pitsil.state.result.fileSelected));
      const want = readIndices(c.cliIndices);
      if (Number(st.selected) !== want.length) {
        throw new Error(`data-selected=${st.selected}, CLI selected ${want.length}`);
      }
      const diff = got.length !== want.length ? -1 : got.findIndex((v, i) => v !== want[i]);
      if (diff !== -1) throw new Error(`selected indices differ from the CLI's (first at position ${diff})`);
      if (problems.length) throw new Error(problems.join('; '));
      ok(`${name} (${want.length} of ${loaded.match(/[\d,]+ points/)?.[0] ?? '?'}; browser ${wall} ms)`);
      if (!shot && spec.screenshot && c.toggles) {
        fs.mkdirSync(path.dirname(spec.screenshot), { recursive: true });
        await page.screenshot({ path: spec.screenshot });
        shot = true;
        ok(`screenshot saved to ${path.relative(process.cwd(), spec.screenshot)}`);
      }
      if (c.toggles) {
        // The layer toggles and the downloads work.
        for (const id of ['show-input', 'show-visible', 'show-pits', 'show-sils']) await page.click(`#${id}`);
        if (spec.screenshot) await page.screenshot({ path: spec.screenshot.replace(/\.png$/, '-layers.png') });
        const [ply] = await Promise.all([page.waitForEvent('download'), page.click('#download-ply')]);
        const bytes = fs.readFileSync(await ply.path());
        const head = bytes.subarray(0, 200).toString('latin1');
        const m = /element vertex (\d+)/.exec(head);
        if (!m || Number(m[1]) !== want.length) throw new Error(`downloaded PLY header: ${head.slice(0, 120)}`);
        const [png] = await Promise.all([page.waitForEvent('download'), page.click('#download-png')]);
        const pb = fs.readFileSync(await png.path());
        if (pb.subarray(1, 4).toString() !== 'PNG') throw new Error('the view download is not a PNG');
        if (problems.length) throw new Error(problems.join('; '));
        ok(`${c.name}: toggles, PLY download (${want.length} vertices) and PNG download`);
      }
    });
  }

  // 3. Drag and drop loads a file; a bad option gives the core's message in #status.
  await withPage(browser, 'drop and bad option', async (page, problems) => {
    await page.goto(base);
    let xyz = 'x,y,z\n';
    for (let i = 0; i < 200; i++) xyz += `${Math.cos(i * 2.4) * (1 + i / 400)},${Math.sin(i * 2.4)},${(i * 0.618) % 1}\n`;
    const dt = await page.evaluateHandle((text) => {
      const d = new DataTransfer();
      d.items.add(new File([text], 'dropped.csv', { type: 'text/csv' }));
      return d;
    }, xyz);
    await page.dispatchEvent('#view', 'drop', { dataTransfer: dt });
    await page.waitForFunction(() => !document.getElementById('reduce').disabled ||
      document.getElementById('status').dataset.state === 'error', null, { timeout: 30000 });
    const loaded = await page.$eval('#status', (s) => s.textContent);
    if (!/dropped\.csv: 200 points/.test(loaded)) throw new Error(`after drop: ${loaded}`);
    await page.fill('#gamma-v', '0.5');
    await page.click('#reduce');
    const st = await waitDone(page, 'data-error', 30000);
    if (!/gamma-v must be a finite number < 0/.test(st.text)) throw new Error(`status: ${st.text}`);
    await page.fill('#gamma-v', 'auto');
    await page.click('#reduce');
    const ok2 = await waitDone(page, 'data-selected', 60000);
    if (ok2.state !== 'done') throw new Error(`status: ${ok2.text}`);
    if (problems.length) throw new Error(problems.join('; '));
    ok(`drag and drop loads a CSV; bad γv: "${st.text.trim()}"; then a run selects ${ok2.selected}`);
  });

  // 4. A bad file gives a clear message in #status (and no page error).
  await withPage(browser, 'bad file message', async (page, problems) => {
    await page.goto(base);
    await page.setInputFiles('#file', {
      name: 'broken.ply', mimeType: 'application/octet-stream',
      buffer: Buffer.from('ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5\n'),
    });
    const st = await waitDone(page, 'data-error', 30000);
    if (st.state !== 'error' || !/broken\.ply/.test(st.text)) throw new Error(`status: ${st.text}`);
    const disabled = await page.$eval('#reduce', (b) => b.disabled);
    if (!disabled) throw new Error('#reduce enabled after a bad file');
    if (problems.length) throw new Error(problems.join('; '));
    ok(`bad file: "${st.text.trim()}"`);
  });
} finally {
  await browser.close();
  child.kill('SIGTERM');
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
