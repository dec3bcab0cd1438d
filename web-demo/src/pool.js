// A pool of compute workers (compute-worker.js) that runs one reduction split into its pieces:
// worker 0 computes V, the cascade jobs (pit and silhouette levels) are spread over all workers,
// then worker 0 combines their sets. The result equals the core's one-call `reduce`.

export class Pool {
  constructor(size) {
    this.size = Math.max(1, size | 0);
    this.workers = [];
    this.pending = new Map();
    this.nextId = 1;
    for (let i = 0; i < this.size; i++) {
      const w = new Worker(new URL('./compute-worker.js', import.meta.url), { type: 'module' });
      w.onmessage = (ev) => {
        const p = this.pending.get(ev.data.id);
        if (!p) return;
        this.pending.delete(ev.data.id);
        if (ev.data.ok) p.resolve(ev.data); else p.reject(new Error(ev.data.error));
      };
      w.onerror = (ev) => {
        ev.preventDefault();
        for (const [id, p] of this.pending) {
          if (p.worker === i) { this.pending.delete(id); p.reject(new Error(`worker ${i} failed: ${ev.message}`)); }
        }
      };
      this.workers.push(w);
    }
    this.loaded = null;
  }

  call(i, msg, transfer = []) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, worker: i });
      this.workers[i].postMessage({ id, ...msg }, transfer);
    });
  }

  /** Copies the points (Float64Array, xyz) into every worker. */
  load(positions) {
    this.loaded = Promise.all(this.workers.map((_, i) => this.call(i, { op: 'load', positions })));
    return this.loaded;
  }

  /**
   * Reduces from `viewpoint` ([x, y, z]) with `options` (plain object, see compute-worker.js).
   * `progress(done, total, what)` is called as pieces finish. Resolves to the combined result
   * with timings: { ..., timings: { visibleMs, jobs: [{ name, ms, worker }], combineMs, wallMs } }.
   */
  async reduce(viewpoint, options, progress = () => {}) {
    const t0 = performance.now();
    await this.loaded;
    const plan = await this.call(0, { op: 'plan', options });
    const total = plan.names.length + 2;
    progress(0, total, 'visible set V');
    const vis = await this.call(0, { op: 'visible', viewpoint, options });
    progress(1, total, `V done; ${plan.names.length} levels on ${Math.min(this.size, plan.names.length)} workers`);
    const sets = new Array(plan.names.length);
    const jobs = [];
    let next = 0;
    let done = 1;
    const runOn = async (w) => {
      while (next < plan.names.length) {
        const k = next++;
        const r = await this.call(w, { op: 'job', viewpoint, gammaV: vis.gammaV, mask: vis.mask, options, job: k });
        sets[k] = r.set;
        jobs[k] = { name: plan.names[k], ms: r.ms, worker: w };
        progress(++done, total, `${plan.names[k]} done`);
      }
    };
    await Promise.all(this.workers.slice(0, Math.max(1, Math.min(this.size, plan.names.length))).map((_, w) => runOn(w)));
    const c = await this.call(0, { op: 'combine', gammaV: vis.gammaV, mask: vis.mask, sets, options });
    progress(total, total, 'done');
    c.timings = { visibleMs: vis.ms, jobs, combineMs: c.ms, wallMs: performance.now() - t0 };
    return c;
  }

  terminate() {
    for (const w of this.workers) w.terminate();
    for (const p of this.pending.values()) p.reject(new Error('cancelled'));
    this.pending.clear();
  }
}
