// Parses a dropped or fetched file off the main thread (see parse.js).
import { parseCloud } from './parse.js';

self.onmessage = (ev) => {
  const { name, buffer } = ev.data;
  const t0 = performance.now();
  try {
    const c = parseCloud(name, new Uint8Array(buffer));
    const transfer = [c.positions.buffer];
    if (c.fileIndex) transfer.push(c.fileIndex.buffer);
    self.postMessage({ ok: true, ...c, ms: performance.now() - t0 }, transfer);
  } catch (e) {
    self.postMessage({ ok: false, error: e && e.message ? e.message : String(e) });
  }
};
