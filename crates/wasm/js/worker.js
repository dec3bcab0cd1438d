// A worker of the pool (pool.js): holds the cloud in its own wasm memory and runs the pieces of
// a reduction (V, one cascade job, combine) on request. Messages { id, op, ... } are handled one
// after another, in order; each is answered with { id, ok, ms, ... } or { id, ok: false, error }.
import { init } from './index.js';
import { combine, jobCount, jobName } from './pitsil.js';
import { cloudOf, optionsOf, reductionOf, using } from './internal.js';

let cloud = null;

const ops = {
  async init({ module }) {
    await init(module);
    return {};
  },
  load({ positions }) {
    if (cloud) cloud.free();
    cloud = null;
    cloud = cloudOf(positions);
    return { count: cloud.length };
  },
  plan({ options }) {
    return using([() => optionsOf(options)], (opts) => {
      const names = [];
      for (let k = 0, n = jobCount(opts); k < n; k++) names.push(jobName(opts, k));
      return { names };
    });
  },
  visible({ viewpoint: [x, y, z], options }) {
    return using([() => optionsOf(options)], (opts) => {
      const gammaV = cloud.resolveGamma(x, y, z, opts);
      const mask = cloud.visibleMask(x, y, z, gammaV, opts);
      return { gammaV, mask, transfer: [mask.buffer] };
    });
  },
  job({ viewpoint: [x, y, z], gammaV, mask, options, job }) {
    return using([() => optionsOf(options)], (opts) => {
      const set = cloud.runJob(x, y, z, gammaV, mask, opts, job);
      return { set, transfer: [set.buffer] };
    });
  },
  combine({ gammaV, mask, sets, options }) {
    const lengths = Uint32Array.from(sets, (s) => s.length);
    const data = new Uint32Array(lengths.reduce((a, b) => a + b, 0));
    let at = 0;
    for (const s of sets) { data.set(s, at); at += s.length; }
    return using([() => optionsOf(options)], (opts) =>
      using([() => combine(opts, gammaV, mask, data, lengths)], (r) => {
        const out = reductionOf(r);
        out.transfer = [out.selectedIndices, out.visible, out.pitLevel, out.silLevel, out.labels].map((a) => a.buffer);
        return out;
      }));
  },
};

async function handle(msg) {
  const { id, op } = msg;
  try {
    if (op !== 'init' && op !== 'load' && !cloud) throw new Error('no cloud loaded: call pool.load(xyz) first');
    const t0 = performance.now();
    const res = await ops[op](msg);
    const { transfer = [], ...rest } = res;
    self.postMessage({ id, ok: true, ms: performance.now() - t0, ...rest }, transfer);
  } catch (e) {
    self.postMessage({ id, ok: false, error: e && e.message ? e.message : String(e) });
  }
}

let queue = Promise.resolve();
self.onmessage = (ev) => { queue = queue.then(() => handle(ev.data)); };
