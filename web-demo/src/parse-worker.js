// Reads a dropped or fetched file off the main thread. By default with pitsil-io compiled to
// wasm (the CLI's own readers: same coordinates, same formats, same messages); with
// `parser: 'js'` with the JS reader of parse.js (PLY and XYZ only). Points with a non-finite
// coordinate are dropped, keeping their file positions, as the CLI does.
import init, { readCloud } from './pkg/pitsil_wasm.js';
import { parseCloud, finish } from './parse.js';

const ready = init({ module_or_path: new URL('./pkg/pitsil_wasm_bg.wasm', import.meta.url) });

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
      const loaded = readCloud(name, new Uint8Array(buffer));
      try {
        const xyz = new Float64Array(loaded.positions);
        c = finish(loaded.format.toUpperCase(), xyz, loaded.length);
        c.sensor = loaded.viewpoint ? Array.from(loaded.viewpoint) : null;
        // The file's up axis as pitsil-io decides it ("z", "-y", ...); +Y where it says none.
        c.up = typeof loaded.up === 'string' ? loaded.up : 'y';
      } finally { loaded.free(); }
    }
    const transfer = [c.positions.buffer];
    if (c.fileIndex) transfer.push(c.fileIndex.buffer);
    self.postMessage({ ok: true, ...c, ms: performance.now() - t0 }, transfer);
  } catch (e) {
    self.postMessage({ ok: false, error: e && e.message ? e.message : String(e) });
  }
};
