// Browser test of the demo: serves dist/ (and the data directory) on 127.0.0.1, drives Debian's
// Chromium headless with playwright-core, and checks the page against `pitsil reduce`.
//
// Usage: node browser.mjs CASES.json
// CASES.json: { dist, dataDir, screenshot, cases: [{ name, file, query: {...}, cliIndices }], live }
// where `file` is relative to dataDir and `cliIndices` is the CLI's --indices output; `live`
// ({ file, n, seed, moves, burst, cli: { "x,y,z": indices file } }) drives live mode.
// Prints "ok - ..." / "not ok - ..." lines and a last line "N passed, M failed"; exits 1 on
// any failure.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { drawCount, median, moveAndSettle, waitDrawn, waitLoaded } from '../bench/live_probe.mjs';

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
    await page.goto(`${base}?live=0`);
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
    // The error above is still on the status line until the run ends.
    await page.evaluate(() => { document.getElementById('status').dataset.state = 'running'; });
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

  // 5. Live mode on a 1M-point cloud (default options, ?seed): previews while the camera moves,
  // the full result when it rests, equal to the CLI's, never a result of an older viewpoint.
  const L = spec.live;
  await withPage(browser, 'live mode', async (page, problems) => {
    const same = (name, got, file) => {
      const want = readIndices(file);
      const diff = got.length !== want.length ? `${got.length} selected, CLI ${want.length}`
        : (() => { const i = got.findIndex((v, k) => v !== want[k]); return i === -1 ? null : `first difference at position ${i}`; })();
      if (diff) notOk(name, diff); else ok(`${name} (${want.length} selected)`);
    };
    const q = new URLSearchParams({ file: `/data/${L.file}`, seed: L.seed });
    await page.goto(`${base}?${q}`);
    await waitLoaded(page, 300000);
    // The load itself is a camera change: its full result arrives without any click.
    await page.waitForFunction(() => window.pitsil.draws.some((d) => d.stage === 'full'), null, { timeout: 300000 });
    const previews = [], fulls = [];
    for (const v of L.moves) {
      const r = await moveAndSettle(page, v, 300000);
      previews.push(r.preview.latencyMs);
      fulls.push(r.full.latencyMs);
      same(`live: full result from ${v.join(',')} equals pitsil reduce --seed ${L.seed}`, r.indices, L.cli[v.join(',')]);
      if (L.cliPreview[v.join(',')]) {
        const pv = await page.evaluate(() => Array.from(window.pitsil.state.lastPreview.fileSelected));
        same(`live: preview from ${v.join(',')} equals pitsil reduce --preview ${L.previewFactor} --seed ${L.seed}`, pv, L.cliPreview[v.join(',')]);
      }
      const st = await page.$eval('#status', (s) => ({ ...s.dataset, text: s.textContent }));
      if (st.stage !== 'full' || st.viewpoint !== v.join(',') || Number(st.selected) !== r.indices.length ||
          !(Number(st.latencyMs) > 0) || !/Full result/.test(st.text)) {
        notOk('live: #status describes the full result', JSON.stringify(st));
      } else ok(`live: #status data-stage=full data-viewpoint=${st.viewpoint} data-selected=${st.selected} data-latency-ms=${st.latencyMs}`);
    }
    // Ten moves 50 ms apart, timed in the page; then the full result must be the last one's.
    const since = await drawCount(page);
    // Each move records how many results had been drawn before it: a draw's position in
    // `draws` then says exactly which moves came before it (timestamps do not: the page's clock
    // is coarse, and a draw and the next move can share one tick).
    const moves = await page.evaluate(async (vs) => {
      const before = [];
      for (const v of vs) {
        before.push(window.pitsil.draws.length);
        window.pitsil.moveCamera(v);
        await new Promise((r) => setTimeout(r, 50));
      }
      return before;
    }, L.burst);
    const last = L.burst[L.burst.length - 1];
    await waitDrawn(page, last, 'full', since, 300000);
    await page.waitForTimeout(500); // anything late would be drawn by now
    const draws = (await page.evaluate(() => window.pitsil.draws)).slice(since);
    const keys = L.burst.map((v) => v.join(','));
    const stale = draws.filter((d, j) => {
      const k = keys.indexOf(d.viewpoint);
      const newest = moves.filter((drawn) => drawn <= since + j).length - 1;
      return k !== newest;
    });
    if (stale.length) notOk('live: no result of an older viewpoint is drawn', JSON.stringify(stale));
    else ok(`live: ${draws.length} draws during and after 10 moves 50 ms apart, each for the newest viewpoint`);
    const fullDraws = draws.filter((d) => d.stage === 'full');
    if (fullDraws.length !== 1 || fullDraws[0].viewpoint !== keys[keys.length - 1]) {
      notOk('live: after the 10 moves the one full result drawn is the last viewpoint\'s', JSON.stringify(fullDraws));
    } else ok(`live: after the 10 moves the only full result drawn is the last viewpoint's (${fullDraws[0].latencyMs.toFixed(0)} ms)`);
    const burstPreviews = draws.filter((d) => d.stage === 'preview').map((d) => d.latencyMs);
    const got = await page.evaluate(() => Array.from(window.pitsil.state.result.fileSelected));
    same(`live: full result after the 10 moves equals pitsil reduce from ${keys[keys.length - 1]}`, got, L.cli[keys[keys.length - 1]]);
    // Latencies: printed; failing only far beyond the targets (the machine is shared).
    const pMed = median([...previews, ...burstPreviews]), fMed = median(fulls);
    console.log(`# live ${L.n} points: preview latency median ${pMed.toFixed(0)} ms (${[...previews, ...burstPreviews].map((x) => x.toFixed(0)).join(', ')}; target 100 ms)`);
    console.log(`# live ${L.n} points: full latency median ${fMed.toFixed(0)} ms after the camera change, ${(fMed - 150).toFixed(0)} ms after the 150 ms rest (${fulls.map((x) => x.toFixed(0)).join(', ')}; target 1500 ms)`);
    const P_FAIL = Number(process.env.PITSIL_PREVIEW_FAIL_MS || 3000), F_FAIL = Number(process.env.PITSIL_FULL_FAIL_MS || 30000);
    if (pMed > P_FAIL) notOk('live: preview latency', `median ${pMed.toFixed(0)} ms > ${P_FAIL} ms (target 100 ms)`);
    else ok(`live: preview latency median ${pMed.toFixed(0)} ms (fails above ${P_FAIL} ms; target 100 ms)`);
    if (fMed > F_FAIL) notOk('live: full latency', `median ${fMed.toFixed(0)} ms > ${F_FAIL} ms (target 1500 ms)`);
    else ok(`live: full latency median ${fMed.toFixed(0)} ms (fails above ${F_FAIL} ms; target 1500 ms)`);
    // Preview dots are sqrt(factor) larger than full ones at the same density.
    await page.screenshot({ path: path.join(path.dirname(spec.screenshot), 'live-full.png') });
    if (problems.length) throw new Error(problems.join('; '));
  });

  // 6. Up axis: the file's (pitsil-io's rule through LoadedCloud.up, else +Y) preselected; the
  // selector turns the camera and moves it to that axis' default view.
  await withPage(browser, 'up axis', async (page, problems) => {
    await page.goto(`${base}?${new URLSearchParams({ file: `/data/${L.file}`, live: '0' })}`);
    await waitLoaded(page, 300000);
    const up0 = await page.$eval('#up', (s) => s.value);
    if (up0 !== 'y') throw new Error(`a PLY file's up is "${up0}", expected "y"`);
    await page.selectOption('#up', 'z');
    const cam = await page.evaluate(() => {
      const s = window.pitsil.state;
      const c = s.cloud.center;
      return { vp: s.exact.viewpoint, c, diag: s.cloud.diag };
    });
    const want = [cam.c[0], cam.c[1] - 1.5 * cam.diag, cam.c[2]];
    if (cam.vp.some((x, i) => Math.abs(x - want[i]) > 1e-9 * cam.diag)) throw new Error(`after up z the camera is at ${cam.vp}, expected ${want}`);
    if (problems.length) throw new Error(problems.join('; '));
    ok(`up axis: PLY preselects +Y; choosing +Z moves the camera to the front view from −Y (${cam.vp.map((x) => x.toFixed(3)).join(', ')})`);
  });
} finally {
  await browser.close();
  child.kill('SIGTERM');
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
