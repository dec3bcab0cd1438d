// The page's test: the main module's checks and the pool's, on the served bunny. The same source
// is bundled by esbuild (dist/) and Vite (vite-dist/) and loaded through an import map
// (unbundled.html).
import * as api from 'pitsil';
import { Pool } from 'pitsil/pool';
import { apiChecks, poolChecks, recorder } from './checks.js';

const mode = document.documentElement.dataset.mode;
const rec = recorder(`chromium ${mode}`);
try {
  const expected = await (await fetch('/expected.json')).json();
  const bytes = new Uint8Array(await (await fetch(`/${expected.file}`)).arrayBuffer());
  await api.init();
  const cloud = await apiChecks(api, bytes, expected, rec);
  await poolChecks(api, Pool, cloud, expected, rec);
} catch (e) {
  rec.results.push({ name: `chromium ${mode}: page`, ok: false, error: String((e && e.stack) || e) });
}
window.testResults = rec.results;
