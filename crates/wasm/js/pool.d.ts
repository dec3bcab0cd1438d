// Types of `pitsil/pool`.
import type { ReduceOptions, Reduction, Viewpoint, Xyz } from './index.js';

/** Options of a Pool. */
export interface PoolOptions {
  /** Number of workers; default `navigator.hardwareConcurrency`. */
  size?: number;
  /** URL of the (bundled) worker.js; default next to pool.js. */
  workerUrl?: URL | string;
  /** The WebAssembly module: URL, bytes or compiled module; default pitsil_bg.wasm next to pool.js. */
  wasm?: URL | string | BufferSource | WebAssembly.Module;
  /**
   * Clouds of at least this many points are reduced in pieces on all the workers, smaller ones
   * whole in one worker (default 65,536).
   */
  splitFrom?: number;
}

/** Cancellation and progress of one `Pool.reduce`. */
export interface ReduceControl {
  /** Aborting it rejects the reduction with `signal.reason` (an AbortError by default). */
  signal?: AbortSignal;
  /** Called as the pieces finish: `done` of `total`, and what finished. */
  onProgress?: (done: number, total: number, what: string) => void;
}

/** Where the time went, in milliseconds (the pieces' times as measured in their workers). */
export interface PoolTimings {
  /** `split`: in pieces on all the workers; `whole`: in one worker (a small cloud, or one worker). */
  mode: 'split' | 'whole';
  /** From the start of the reduction to its result, on the calling thread. */
  wallMs: number;
  /** The whole reduction in its worker (`whole` only). */
  reduceMs?: number;
  /** γv, on worker 0 (`split` only). */
  gammaMs?: number;
  /**
   * The points put in direction order about the viewpoint, on each worker; worker 0's entry is
   * the time it took to take worker 1's copy (`split` only).
   */
  viewMs?: number[];
  /** V's hull, on worker 0 (`split` only). */
  visibleMs?: number;
  /** Each cascade job (`split` only). */
  jobs?: { name: string; ms: number; worker: number }[];
  /** Combining the sets, on worker 0 (`split` only). */
  combineMs?: number;
}

/** A reduction by the pool: `reduce`'s result plus timings. */
export interface PoolReduction extends Reduction {
  timings: PoolTimings;
}

/** A pool of Web Workers running reductions of one loaded cloud, level jobs in parallel. */
export class Pool {
  constructor(options?: PoolOptions | number);
  /** Number of workers. */
  readonly size: number;
  /** The promise of the latest `load` (null before the first). */
  readonly loaded: Promise<{ count: number; noiseScale: [number, number] }> | null;
  /** How many workers were replaced because their reduction was cancelled. */
  readonly restarts: number;
  /** Copies the points into every worker; resolves to their count and `noiseScale` (measured at load). */
  load(xyz: Xyz): Promise<{ count: number; noiseScale: [number, number] }>;
  /** The reduction of the loaded points; equals `reduce(xyz, viewpoint, options)`. */
  reduce(
    viewpoint: Viewpoint,
    options?: ReduceOptions,
    control?: ReduceControl | ((done: number, total: number, what: string) => void),
  ): Promise<PoolReduction>;
  /** Terminates the workers; pending and later operations reject. */
  terminate(): void;
}
