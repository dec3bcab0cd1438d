// One worker of the pool: holds the cloud in wasm memory and runs the pieces of a reduction
// (V, one cascade job, combine) on request. Messages: { id, op, ... } -> { id, ok, ... }.
import init, { Cloud, Options, combine, jobCount, jobName } from './pkg/pitsil_wasm.js';

const ready = init({ module_or_path: new URL('./pkg/pitsil_wasm_bg.wasm', import.meta.url) });
let cloud = null;

/** wasm Options from the page's plain options object. */
export function makeOptions(o) {
  const opts = new Options();
  opts.setGammaV(o.gammaV === null || o.gammaV === undefined ? undefined : o.gammaV);
  if (o.pitE) opts.setPitLevels(Float64Array.from(o.pitE), Float64Array.from(o.tones));
  if (o.silE) opts.setSilLevels(Float64Array.from(o.silE), Float64Array.from(o.silTones));
  opts.setSeed(BigInt(o.seed || 0));
  opts.setRange(!!o.range);
  return opts;
}

const ops = {
  load({ positions }) {
    if (cloud) cloud.free();
    cloud = Cloud.fromF64(positions);
    return { n: cloud.length };
  },
  plan({ options }) {
    const opts = makeOptions(options);
    try {
      opts.validate();
      const n = jobCount(opts);
      const names = [];
      for (let k = 0; k < n; k++) names.push(jobName(opts, k));
      return { names };
    } finally { opts.free(); }
  },
  visible({ viewpoint, options }) {
    const opts = makeOptions(options);
    try {
      const [x, y, z] = viewpoint;
      const gammaV = cloud.resolveGamma(x, y, z, opts);
      const mask = cloud.visibleMask(x, y, z, gammaV, opts);
      return { gammaV, mask, transfer: [mask.buffer] };
    } finally { opts.free(); }
  },
  job({ viewpoint, gammaV, mask, options, job }) {
    const opts = makeOptions(options);
    try {
      const [x, y, z] = viewpoint;
      const set = cloud.runJob(x, y, z, gammaV, mask, opts, job);
      return { set, transfer: [set.buffer] };
    } finally { opts.free(); }
  },
  combine({ gammaV, mask, sets, options }) {
    const opts = makeOptions(options);
    let r;
    try {
      const lengths = Uint32Array.from(sets, (s) => s.length);
      const data = new Uint32Array(lengths.reduce((a, b) => a + b, 0));
      let at = 0;
      for (const s of sets) { data.set(s, at); at += s.length; }
      r = combine(opts, gammaV, mask, data, lengths);
      const out = {
        gammaV: r.gammaV,
        labels: r.labels,
        pitLevel: r.pitLevel,
        silLevel: r.silLevel,
        selectedIndices: r.selectedIndices,
        visibleCount: r.visibleCount,
        pitCounts: Array.from(r.pitCounts),
        silCounts: Array.from(r.silCounts),
        pitKept: Array.from(r.pitKept),
        silKept: Array.from(r.silKept),
      };
      out.transfer = [out.labels.buffer, out.pitLevel.buffer, out.silLevel.buffer, out.selectedIndices.buffer];
      return out;
    } finally { opts.free(); if (r) r.free(); }
  },
};

self.onmessage = async (ev) => {
  const { id, op } = ev.data;
  try {
    await ready;
    const t0 = performance.now();
    const res = ops[op](ev.data);
    const transfer = res.transfer || [];
    delete res.transfer;
    self.postMessage({ id, ok: true, ms: performance.now() - t0, ...res }, transfer);
  } catch (e) {
    self.postMessage({ id, ok: false, error: e && e.message ? e.message : String(e) });
  }
};
