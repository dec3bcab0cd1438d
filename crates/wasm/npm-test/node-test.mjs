// The installed package in Node: `import ... from 'pitsil'` resolves to node.js, whose init()
// reads the .wasm from disk. Prints one line per check and "N passed, M failed" last.
import assert from 'node:assert/strict';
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
// The @example blocks of the package's index.d.ts, run as they are written (their imports of
// 'pitsil' and 'node:assert/strict' bound to the installed package and to assert).
const declarations = fs.readFileSync('node_modules/pitsil/index.d.ts', 'utf8');
const examples = [...declarations.matchAll(/@example\s*\n\s*\* ```js\n([\s\S]*?)\n\s*\* ```/g)].map((m) =>
  m[1].split('\n').map((l) => l.replace(/^\s*\* ?/, '')).filter((l) => !/^import /.test(l)).join('\n'));
await rec.check(`the ${examples.length} @example blocks of index.d.ts run`, async () => {
  if (examples.length < 7) throw new Error(`only ${examples.length} examples found`);
  const AsyncFunction = (async () => {}).constructor;
  for (const code of examples) await new AsyncFunction('assert', ...Object.keys(api), code)(assert, ...Object.values(api));
});
for (const r of rec.results) console.log(`${r.ok ? 'ok' : 'FAILED'} ${r.name}${r.ok ? '' : `\n${r.error}`}`);
const failed = rec.results.filter((r) => !r.ok).length;
console.log(`${rec.results.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
