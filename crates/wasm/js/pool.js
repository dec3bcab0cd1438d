// pitsil/pool: the reduction spread over a pool of Web Workers (worker.js), each holding its own
// copy of the cloud. Worker 0 computes γv and the visible set V while the pit jobs (hulls of all
// points, which do not need V) start on the other workers; the silhouette jobs (hulls of V) follow
// V on whichever worker is free; worker 0 combines the sets: the result equals `reduce` of the
// main module. Small clouds are reduced whole in one worker.
//
// Operations (load, reduce) run one after another, in call order. A reduction cancelled through
// its AbortSignal rejects at once; the workers still busy with it are terminated and replaced
// (with the wasm module compiled once and the cloud reloaded), so that stale work never delays
// the next reduction and a cancelled one never resolves.
import { checkKeys, checkXyz, viewpointOf } from './internal.js';

/** The compiled wasm module from a URL, string, bytes or an already compiled module. */
async function compileWasm(source) {
  if (source instanceof WebAssembly.Module) return source;
  if (source instanceof ArrayBuffer || ArrayBuffer.isView(source)) return WebAssembly.compile(source);
  const response = await fetch(source);
  if (!response.ok) throw new Error(`pitsil pool: could not fetch ${source}: HTTP ${response.status}`);
  return WebAssembly.compile(await response.arrayBuffer());
}

/**
 * Default `splitFrom`: smaller clouds are reduced whole in one worker, since their hulls take
 * a few milliseconds each, less than the messages between the workers would add
 * (web-demo/SPEED.md).
 */
const SPLIT_FROM = 65536;
const NO_POINTS = new Uint32Array(0);

const terminatedError = () => new DOMException('the pitsil pool was terminated', 'AbortError');

export class Pool {
  #workerUrl;
  #module;
  #slots;
  #positions = null;
  #noiseScale = null;
  #loaded = null;
  #queue = Promise.resolve();
  #nextId = 1;
  #terminated = false;
  #restarts = 0;
  #splitFrom;

  /**
   * `options`: `size` (number of workers, default `navigator.hardwareConcurrency`), `workerUrl`
   * (where the bundled worker.js is, default next to this module), `wasm` (URL, bytes or
   * WebAssembly.Module of pitsil_bg.wasm, default next to this module), `splitFrom` (clouds of
   * at least this many points are reduced in pieces on all the workers, smaller ones whole in
   * one worker; default 65,536). A number is the size.
   */
  constructor(options = {}) {
    const o = checkKeys('Pool options', typeof options === 'number' ? { size: options } : options, ['size', 'workerUrl', 'wasm', 'splitFrom']);
    if (typeof Worker !== 'function') {
      throw new Error('pitsil/pool needs Web Workers (a browser or Deno); in Node call reduce() of "pitsil"');
    }
    const cores = typeof navigator !== 'undefined' && navigator.hardwareConcurrency;
    const size = o.size === undefined ? cores || 2 : o.size;
    if (!Number.isInteger(size) || size < 1) throw new Error(`Pool options: size must be a positive integer, not ${size}`);
    const splitFrom = o.splitFrom === undefined ? SPLIT_FROM : o.splitFrom;
    if (typeof splitFrom !== 'number' || !(splitFrom >= 0)) throw new Error(`Pool options: splitFrom must be a number of points >= 0, not ${splitFrom}`);
    this.#splitFrom = splitFrom;
    /** Number of workers. */
    this.size = size;
    this.#workerUrl = o.workerUrl;
    this.#module = compileWasm(o.wasm === undefined ? new URL('./pitsil_bg.wasm', import.meta.url) : o.wasm);
    this.#module.catch(() => {});
    this.#slots = Array.from({ length: size }, () => this.#spawn());
  }

  /** The promise of the latest `load` (null before the first): await it to know the cloud is in. */
  get loaded() { return this.#loaded; }

  /** How many workers were terminated and replaced because their reduction was cancelled. */
  get restarts() { return this.#restarts; }

  #spawn() {
    const worker = this.#workerUrl === undefined
      ? new Worker(new URL('./worker.js', import.meta.url), { type: 'module' })
      : new Worker(this.#workerUrl, { type: 'module' });
    const slot = { worker, pending: new Map(), ready: null };
    worker.onmessage = (ev) => {
      const p = slot.pending.get(ev.data.id);
      if (!p) return;
      slot.pending.delete(ev.data.id);
      if (ev.data.ok) p.resolve(ev.data); else p.reject(new Error(ev.data.error));
    };
    worker.onerror = (ev) => {
      ev.preventDefault();
      const e = new Error(`pitsil pool: a worker failed${ev.message ? `: ${ev.message}` : ' to load (is worker.js served next to pool.js, or workerUrl set?)'}`);
      for (const p of slot.pending.values()) p.reject(e);
      slot.pending.clear();
      slot.ready = Promise.reject(e);
      slot.ready.catch(() => {});
    };
    const positions = this.#positions;
    // A replacement worker is given the noise its predecessor measured on these points.
    const noiseScale = this.#noiseScale;
    slot.ready = this.#module
      .then((module) => this.#post(slot, { op: 'init', module }))
      .then(() => positions && this.#post(slot, { op: 'load', positions, noiseScale }));
    slot.ready.catch(() => {});
    return slot;
  }

  #post(slot, msg, run = null, transfer = []) {
    const id = this.#nextId++;
    return new Promise((resolve, reject) => {
      slot.pending.set(id, { resolve, reject, run });
      try {
        slot.worker.postMessage({ id, ...msg }, transfer);
      } catch (e) {
        slot.pending.delete(id);
        reject(e);
      }
    });
  }

  /**
   * Posts `msg` to worker `i` once it is ready, unless `run` was cancelled meanwhile
   * (`transfer`: the buffers it hands over).
   */
  async #call(i, msg, run = null, transfer = []) {
    await this.#slots[i].ready;
    if (this.#terminated) throw terminatedError();
    if (run && run.cancelled) throw run.reason;
    return this.#post(this.#slots[i], msg, run, transfer);
  }

  #enqueue(op) {
    const p = this.#queue.then(op);
    this.#queue = p.catch(() => {});
    return p;
  }

  #alive() {
    if (this.#terminated) throw new Error('the pitsil pool was terminated');
  }

  /**
   * Copies the points (Float64Array or Float32Array, x, y, z interleaved) into every worker;
   * reductions after this call use them. Resolves to `{ count, noiseScale }` (the cloud's
   * `noiseScale`, measured by a worker at load).
   */
  load(xyz) {
    try {
      this.#alive();
      checkXyz(xyz);
    } catch (e) {
      return Promise.reject(e);
    }
    const positions = xyz.slice();
    this.#loaded = this.#enqueue(async () => {
      this.#positions = positions;
      this.#noiseScale = null;
      try {
        const r = await Promise.all(this.#slots.map((_, i) => this.#call(i, { op: 'load', positions })));
        this.#noiseScale = r[0].noiseScale;
        return { count: r[0].count, noiseScale: Array.from(r[0].noiseScale) };
      } catch (e) {
        this.#positions = null;
        throw e;
      }
    });
    return this.#loaded;
  }

  /**
   * The reduction of the loaded points from `viewpoint` with `options` (those of `reduce`).
   * `control`: `signal` (an AbortSignal: the promise then rejects with `signal.reason`, an
   * AbortError unless given another) and `onProgress(done, total, what)`; a function is taken
   * as `onProgress`. Resolves to `reduce`'s result plus `timings`.
   */
  reduce(viewpoint, options = {}, control = {}) {
    let vp, signal, onProgress;
    try {
      this.#alive();
      const c = typeof control === 'function' ? { onProgress: control } : checkKeys('pool.reduce control', control, ['signal', 'onProgress']);
      ({ signal, onProgress = () => {} } = c);
      vp = viewpointOf(viewpoint);
    } catch (e) {
      return Promise.reject(e);
    }
    if (signal && signal.aborted) return Promise.reject(signal.reason);
    const run = { cancelled: false, reason: null };
    return new Promise((resolve, reject) => {
      const onAbort = () => {
        run.cancelled = true;
        run.reason = signal.reason;
        reject(signal.reason);
        this.#cancel(run);
      };
      if (signal) signal.addEventListener('abort', onAbort, { once: true });
      this.#enqueue(() => (run.cancelled ? null : this.#run(run, vp, options, onProgress)))
        .then(resolve, reject)
        .finally(() => { if (signal) signal.removeEventListener('abort', onAbort); });
    });
  }

  /** Terminates and replaces the workers that hold work of the cancelled `run`. */
  #cancel(run) {
    for (let i = 0; i < this.#slots.length; i++) {
      const slot = this.#slots[i];
      if (![...slot.pending.values()].some((p) => p.run === run)) continue;
      slot.worker.terminate();
      for (const p of slot.pending.values()) p.reject(run.reason);
      slot.pending.clear();
      this.#restarts++;
      if (!this.#terminated) this.#slots[i] = this.#spawn();
    }
  }

  async #run(run, viewpoint, options, onProgress) {
    if (!this.#positions) throw new Error('pitsil pool: no cloud loaded: call pool.load(xyz) first');
    const progress = (...a) => { if (!run.cancelled) onProgress(...a); };
    if (this.size === 1 || this.#positions.length / 3 < this.#splitFrom) return this.#runWhole(run, viewpoint, options, progress);
    const t0 = performance.now();
    const call = (w, op, msg = {}, transfer = []) => this.#call(w, { op, viewpoint, options, ...msg }, run, transfer);
    // Worker 0 computes γv, then V. Meanwhile the other workers put the points in direction
    // order about the viewpoint (once per view, for all their hulls), and worker 1 hands its
    // rays to worker 0, which then need not compute them.
    const gamma = call(0, 'gamma');
    const views = this.#slots.map((_, w) => (w === 0 ? null : call(w, 'view', { share: w === 1 })));
    const handed = views[1].then((r) => ({
      ms: r.ms,
      set: call(0, 'setView', { rays: r.rays, order: r.order }, [r.rays.buffer, r.order.buffer]),
    }));
    handed.catch(() => {});
    for (const v of views) if (v) v.catch(() => {}); // a failure reaches the worker's next call too
    // Worker 0 gets the rays before the V request (its messages are handled in order).
    const [{ gammaV, names, ms: gammaMs }, shared] = await Promise.all([gamma, handed]);
    const total = names.length + 2; // V, the jobs, combine
    let done = 0;
    progress(done, total, 'visible set V');
    const visible = call(0, 'visible', { gammaV });
    visible.then(() => progress(++done, total, 'V done'), () => {});
    // The pit jobs do not need V: they start on the other workers at once, beside V's hull;
    // the silhouette jobs (hulls of V) once V is known. Pits first: they are the larger hulls.
    const pits = [], sils = [];
    names.forEach((name, k) => (name.startsWith('pit') ? pits : sils).push(k));
    const sets = new Array(names.length);
    const jobs = new Array(names.length);
    const runOn = async (w) => {
      if (w === 0) await visible;
      for (;;) {
        let k = pits.shift();
        let v = NO_POINTS;
        if (k === undefined) {
          k = sils.shift();
          if (k === undefined) return;
          v = (await visible).visible;
        }
        const r = await call(w, 'job', { gammaV, visible: v, job: k });
        sets[k] = r.set;
        jobs[k] = { name: names[k], ms: r.ms, worker: w };
        progress(++done, total, `${names[k]} done`);
      }
    };
    await Promise.all(this.#slots.map((_, w) => runOn(w)));
    const vis = await visible;
    const c = await call(0, 'combine', { gammaV, visible: vis.visible, sets });
    progress(total, total, 'done');
    const { id, ok, ms, ...result } = c;
    result.timings = {
      mode: 'split',
      gammaMs,
      viewMs: await Promise.all(views.map((v) => (v ? v.then((r) => r.ms) : shared.set.then((r) => r.ms)))),
      visibleMs: vis.ms,
      jobs,
      combineMs: ms,
      wallMs: performance.now() - t0,
    };
    return result;
  }

  /** The whole reduction in worker 0 (small clouds, where the pieces' round trips would dominate). */
  async #runWhole(run, viewpoint, options, progress) {
    const t0 = performance.now();
    progress(0, 1, 'reduction');
    const { id, ok, ms, ...result } = await this.#call(0, { op: 'reduce', viewpoint, options }, run);
    progress(1, 1, 'done');
    result.timings = { mode: 'whole', reduceMs: ms, wallMs: performance.now() - t0 };
    return result;
  }

  /** Terminates the workers; pending and later operations reject. */
  terminate() {
    this.#terminated = true;
    for (const slot of this.#slots) {
      slot.worker.terminate();
      for (const p of slot.pending.values()) p.reject(terminatedError());
      slot.pending.clear();
    }
  }
}
