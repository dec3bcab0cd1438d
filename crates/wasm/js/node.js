// The package's entry point in Node: the same API as index.js, but `init()` reads the .wasm file
// with fs (Node's fetch has no file: URLs).
import { readFile } from 'node:fs/promises';
import { init as initFrom } from './index.js';

export * from './index.js';

/** As `init` of index.js; a file: URL, a path string or no argument is read from disk. */
export async function init(source) {
  let s = source === undefined ? new URL('./pitsil_bg.wasm', import.meta.url) : source;
  if (s instanceof URL && s.protocol === 'file:') s = await readFile(s);
  else if (typeof s === 'string' && !/^[a-z][a-z0-9+.-]*:\/\//i.test(s)) s = await readFile(s);
  else if (typeof s === 'string' && s.startsWith('file:')) s = await readFile(new URL(s));
  return initFrom(s);
}
