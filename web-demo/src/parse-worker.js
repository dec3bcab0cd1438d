// Reads a dropped or fetched file off the main thread. By default with pitsil-io compiled to
// wasm (the CLI's own readers: same coordinates, same formats, same messages); with
// `parser: 'js'` with the JS reader of parse.js (PLY and XYZ only). Points with a non-finite
// coordinate are dropped, keeping their file positions, as the CLI does.
import { init, readCloud } from './vendor/pitsil/index.js';
import { parseCloud } from './parse.js';

const ready = init();

self.onmessage = async (ev) => {
  const { name, buffer, parser } = ev.data;
  try {
    await ready;
    const t0 = performance.now();
    let c;
    if (parser === 'js') {
      c = parseCloud(name, new Uint8Array(buffer));
      c.up = 'y';
    } else {
      const r = readCloud(name, new Uint8Array(buffer));
      const dropped = r.records - r.count;
      c = { positions: r.positions, fileIndex: dropped ? r.fileIndices : null, total: r.records, dropped, format: r.format.toUpperCase(), sensor: r.viewpoint };
      // The file's up axis as pitsil-io decides it ("z", "-y", ...).
      c.up = r.up;
    }
    const transfer = [c.positions.buffer];
    if (c.fileIndex) transfer.push(c.fileIndex.buffer);
    self.postMessage({ ok: true, ...c, ms: performance.now() - t0 }, transfer);
  } catch (e) {
    self.postMessage({ ok: false, error: e && e.message ? e.message : String(e) });
  }
};
