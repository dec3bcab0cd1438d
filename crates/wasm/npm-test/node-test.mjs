// The installed package in Node: `import ... from 'pitsil'` resolves to node.js, whose init()
// reads the .wasm from disk. Prints one line per check and "N passed, M failed" last.
import fs from 'node:fs';
import * as api from 'pitsil';
import { apiChecks, recorder, throwsError } from './checks.js';

const expected = JSON.parse(fs.readFileSync('expected.json', 'utf8'));
const rec = recorder('node');
await rec.check('calls before init throw', () => throwsError(() => api.hull(new Float64Array(12)), /await init\(\)/, 'before init'));
await api.init();
await apiChecks(api, fs.readFileSync(expected.file), expected, rec);
await rec.check('pitsil/pool says it needs Web Workers', async () => {
  const { Pool } = await import('pitsil/pool');
  throwsError(() => new Pool(2), /needs Web Workers/, 'Pool in Node');
});
for (const r of rec.results) console.log(`${r.ok ? 'ok' : 'FAILED'} ${r.name}${r.ok ? '' : `\n${r.error}`}`);
const failed = rec.results.filter((r) => !r.ok).length;
console.log(`${rec.results.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
