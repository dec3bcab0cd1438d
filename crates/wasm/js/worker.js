// A worker of the pool (pool.js): holds the cloud in its own wasm memory and runs the pieces of
// a reduction (γv, the rays of a view, V, one cascade job, combine) or a whole reduction on
// request. Messages { id, op, ... } are handled one after another, in order; each is answered
// with { id, ok, ms, ... } or { id, ok: false, error }.
import { init } from './index.js';
import { jobCount, jobName } from './pitsil.js';
import { cloudOf, optionsOf, reductionOf, using } from './internal.js';

let cloud = null;

/** The plain result of a wasm Reduction, its arrays transferred. */
function transferred(r) {
  const out = reductionOf(r);
  out.transfer = [out.selectedIndices, out.visible, out.pitLevel, out.silLevel, out.labels].map((a) => a.buffer);
  return out;
}

const ops = {
  async init({ module }) {
    await init(module);
    return {};
  },
  load({ positions, noiseScale = null }) {
    if (cloud) cloud.free();
    cloud = null;
    cloud = cloudOf(positions);
    // The automatic γv and pit levels read the cloud's noise: measured now, so that no view
    // waits for it, unless another worker measured it on the same points already.
    if (noiseScale === null) noiseScale = cloud.noiseScale();
    else cloud.setNoiseScale(noiseScale);
    return { count: cloud.length, noiseScale };
  },
  gamma({ viewpoint: [x, y, z], options }) {
    return using([() => optionsOf(options)], (opts) => {
      const names = [];
      for (let k = 0, n = jobCount(opts); k < n; k++) names.push(jobName(opts, k));
      return { gammaV: cloud.resolveGamma(x, y, z, opts), names };
    });
  },
  view({ viewpoint: [x, y, z], share = false }) {
    cloud.prepareView(x, y, z);
    if (!share) return {};
    const rays = cloud.viewRays();
    const order = cloud.viewOrder();
    return { rays, order, transfer: [rays.buffer, order.buffer] };
  },
  setView({ viewpoint: [x, y, z], rays, order }) {
    cloud.setView(x, y, z, rays, order);
    return {};
  },
  visible({ viewpoint: [x, y, z], gammaV, options }) {
    return using([() => optionsOf(options)], (opts) => {
      const visible = cloud.visibleSet(x, y, z, gammaV, opts);
      return { visible, transfer: [visible.buffer] };
    });
  },
  job({ viewpoint: [x, y, z], gammaV, visible, options, job }) {
    return using([() => optionsOf(options)], (opts) => {
      const set = cloud.jobSet(x, y, z, gammaV, visible, opts, job);
      return { set, transfer: [set.buffer] };
    });
  },
  combine({ gammaV, visible, sets, options }) {
    const lengths = Uint32Array.from(sets, (s) => s.length);
    const data = new Uint32Array(lengths.reduce((a, b) => a + b, 0));
    let at = 0;
    for (const s of sets) { data.set(s, at); at += s.length; }
    return using([() => optionsOf(options)], (opts) =>
      using([() => cloud.combine(opts, gammaV, visible, data, lengths)], transferred));
  },
  reduce({ viewpoint: [x, y, z], options }) {
    return using([() => optionsOf(options)], (opts) => using([() => cloud.reduce(x, y, z, opts)], transferred));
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
