// Drives the demo's live mode from Playwright: the page's test hooks are
// `window.pitsil.moveCamera([x, y, z])` and `window.pitsil.draws`, one entry per result drawn:
// { stage, viewpoint ("x,y,z"), selected, latencyMs, t (performance.now() when drawn) }.

/** Waits until the page has loaded its cloud (the Reduce button is enabled) or failed. */
export async function waitLoaded(page, timeoutMs) {
  await page.waitForFunction(() => !document.getElementById('reduce').disabled ||
    document.getElementById('status').dataset.state === 'error', null, { timeout: timeoutMs });
  const st = await page.evaluate(() => ({ text: document.getElementById('status').textContent,
    disabled: document.getElementById('reduce').disabled }));
  if (st.disabled) throw new Error(`load failed: ${st.text}`);
  return st.text;
}

/**
 * Waits for a draw of `stage` for `viewpoint` ([x, y, z]) after the first `since` draws, or an
 * error on the status line; returns the draw.
 */
export async function waitDrawn(page, viewpoint, stage, since, timeoutMs) {
  const key = viewpoint.join(',');
  await page.waitForFunction(([k, s, n]) => window.pitsil.draws.slice(n).some((d) => d.viewpoint === k && d.stage === s) ||
    document.getElementById('status').dataset.state === 'error', [key, stage, since], { timeout: timeoutMs, polling: 25 });
  const d = await page.evaluate(([k, s, n]) => window.pitsil.draws.slice(n).find((e) => e.viewpoint === k && e.stage === s),
    [key, stage, since]);
  if (!d) throw new Error(await page.$eval('#status', (s) => s.textContent));
  return d;
}

/** The number of draws so far. */
export const drawCount = (page) => page.evaluate(() => window.pitsil.draws.length);

/**
 * Moves the camera to `viewpoint` and waits for its preview (when live) and its full result;
 * returns { preview, full } (the draws) and the full result's file indices as `indices`.
 */
export async function moveAndSettle(page, viewpoint, timeoutMs, { live = true } = {}) {
  const since = await drawCount(page);
  await page.evaluate((v) => window.pitsil.moveCamera(v), viewpoint);
  const preview = live ? await waitDrawn(page, viewpoint, 'preview', since, timeoutMs) : null;
  const full = await waitDrawn(page, viewpoint, 'full', since, timeoutMs);
  const indices = await page.evaluate(() => Array.from(window.pitsil.state.result.fileSelected));
  return { preview, full, indices };
}

/** Viewpoints around the unit-scale clouds of surface.mjs: `k` of them on a circle of radius 3.2 at a fixed elevation. */
export function orbitViewpoints(k, phase = 0) {
  const out = [];
  for (let i = 0; i < k; i++) {
    const a = phase + (2 * Math.PI * i) / k;
    out.push([+(3.2 * Math.sin(a)).toFixed(6), 0.9, +(3.2 * Math.cos(a)).toFixed(6)]);
  }
  return out;
}

/** The median of a list of numbers. */
export function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
}
