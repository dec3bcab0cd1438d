// Types of the main module of the npm package `pitsil` (index.js in browsers and bundlers,
// node.js in Node: the same API).

/** Points, x, y, z interleaved (e.g. a three.js BufferGeometry's `position.array`). */
export type Xyz = Float64Array | Float32Array;

/** A viewpoint: `[x, y, z]` or an object with `x`, `y`, `z` (such as a three.js Vector3). */
export type Viewpoint = readonly [number, number, number] | { readonly x: number; readonly y: number; readonly z: number };

/** What `init` loads the WebAssembly module from. */
export type WasmSource = URL | string | Response | BufferSource | WebAssembly.Module;

/** Options of `reduce`: the CLI's `pitsil reduce` flags; the core's defaults where left out. */
export interface ReduceOptions {
  /** Seed of the per-point random draws (`--seed`), 0 to 2^64-1; default 0. */
  seed?: number | bigint | string;
  /** γv of the visible set (`--gamma-v`): a number < 0 or "auto" (default; `null` too). */
  gammaV?: number | 'auto' | null;
  /** Pit level divisors e_j, 0 < e <= 1 (`--pit-e`). */
  pitE?: ArrayLike<number>;
  /** Pit level tones, 0 to 1, one per level (`--tones`); default 1, 0.5, 0.25, ... */
  tones?: ArrayLike<number>;
  /** Silhouette level divisors s_j, 0 < s <= 1 (`--sil-e`). */
  silE?: ArrayLike<number>;
  /** Silhouette level tones (`--sil-tones`). */
  silTones?: ArrayLike<number>;
  /** Range data, one scan from one sensor (`--range`): V is every point. */
  range?: boolean;
  /**
   * The points are a preview subsample of a larger cloud (the CLI's `--preview`): that cloud's
   * `noiseScale` and `factor`, its points per subsample point (at least 1). With the automatic
   * γv the pit levels then read that cloud's noise, as the full reduction's do.
   */
  subsampleOf?: SubsampleOf | null;
}

/** The cloud a preview subsample was drawn from (`ReduceOptions.subsampleOf`). */
export interface SubsampleOf {
  /** `noiseScale(xyz)` of the full cloud: `[ratio, coarseRatio]`. */
  noiseScale: ArrayLike<number>;
  /** Points of the full cloud per point of the subsample, n / m. */
  factor: number;
}

/** The result of a reduction; indices are positions in the `xyz` given. */
export interface Reduction {
  /** The selected points' indices, ascending (the CLI's `--indices`, before mapping to file records). */
  selectedIndices: Uint32Array;
  /** 1 where the point is in the visible set V, else 0. */
  visible: Uint8Array;
  /** Smallest pit level (1-based) holding the point, 0 if none. */
  pitLevel: Uint8Array;
  /** Smallest silhouette level (1-based) holding the point, 0 if none. */
  silLevel: Uint8Array;
  /** γv actually used. */
  gammaV: number;
  /** Packed labels per point: bit 0 visible, bit 1 in a pit level, bit 2 in a silhouette level, bit 3 selected. */
  labels: Uint8Array;
  /** Number of points in V. */
  visibleCount: number;
  /** Size of each pit level's set (before tones). */
  pitCounts: number[];
  /** Size of each silhouette level's set (before tones). */
  silCounts: number[];
  /** Kept points per pit level. */
  pitKept: number[];
  /** Kept points per silhouette level. */
  silKept: number[];
}

/** Options of `hpr`: at most one of them. */
export interface HprOptions {
  /** Exponent of the exponential inversion, < 0; automatic when neither option is given. */
  gamma?: number;
  /** Radius of Katz 2007 spherical flipping, > 0. */
  radius?: number;
}

/** A point-cloud file read by `readCloud`. */
export interface LoadedCloud {
  /** The finite points, x, y, z interleaved, in file order. */
  positions: Float64Array;
  /** Number of finite points. */
  count: number;
  /** Record number in the file of each point (`--indices` of the CLI are these). */
  fileIndices: Uint32Array;
  /** Number of records in the file, finite or not. */
  records: number;
  /** The format's short name: "ply", "xyz", "pcd", ... */
  format: string;
  /** The sensor position the file states (PCD VIEWPOINT, PTX), if any. */
  viewpoint: [number, number, number] | null;
  /** The file's up axis as `pitsil info` reports it: "x", "y", "z", "-x", "-y" or "-z". */
  up: 'x' | 'y' | 'z' | '-x' | '-y' | '-z';
}

/**
 * Loads the WebAssembly module (by default pitsil_bg.wasm next to the module). Every other
 * function throws until it has resolved.
 *
 * @example
 * ```js
 * import { init, hull } from 'pitsil';
 * await init(); // Node reads the .wasm from disk; browsers fetch it next to the module
 * hull(new Float64Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1])).length; // 4
 * ```
 */
export function init(source?: WasmSource): Promise<void>;
/** Like `init`, synchronously, from the bytes or a compiled module. */
export function initSync(bytesOrModule: BufferSource | WebAssembly.Module): void;
/**
 * The reduction of Katz & Tal 2013 (`pitsil reduce`). Throws an Error with the core's message on bad input.
 *
 * @example
 * ```js
 * import assert from 'node:assert/strict';
 * import { init, reduce } from 'pitsil';
 * await init();
 * const n = 2000;
 * const xyz = new Float64Array(3 * n);
 * for (let i = 0; i < n; i++) {
 *   const t = i * 2.399963, z = 1 - (2 * (i + 0.5)) / n, r = Math.sqrt(1 - z * z) * (1 + 0.05 * Math.sin(7 * t));
 *   xyz.set([r * Math.cos(t), r * Math.sin(t), z], 3 * i);
 * }
 * const r = reduce(xyz, [0, 0, 5], { seed: 1 }); // a bumpy sphere seen from +Z
 * assert.ok(r.selectedIndices.length > 0 && r.selectedIndices.length < r.visibleCount);
 * assert.deepEqual(reduce(xyz, [0, 0, 5], { seed: 1 }).selectedIndices, r.selectedIndices); // seeded
 * assert.throws(() => reduce(xyz, [0, 0, 5], { gammaV: 0.5 }), /gamma-v must be a finite number < 0/);
 * ```
 */
export function reduce(xyz: Xyz, viewpoint: Viewpoint, options?: ReduceOptions): Reduction;
/**
 * Hidden point removal (`pitsil visible`): the visible points' indices, ascending.
 *
 * @example
 * ```js
 * import assert from 'node:assert/strict';
 * import { init, hpr } from 'pitsil';
 * await init();
 * // The corners of a unit cube seen from above its top face.
 * const cube = new Float64Array([0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 1, 0, 0, 1, 0, 1, 1, 1, 0, 1, 1, 1]);
 * assert.deepEqual(Array.from(hpr(cube, [0.5, 0.5, 5])), [1, 3, 5, 7]); // automatic γ
 * assert.equal(hpr(cube, [0.5, 0.5, 5], { radius: 100 }).length, 8); // Open3D's spherical flipping
 * ```
 */
export function hpr(xyz: Xyz, viewpoint: Viewpoint, options?: HprOptions): Uint32Array;
/**
 * Indices of the exact convex hull's vertices, ascending (`pitsil hull --indices`).
 *
 * @example
 * ```js
 * import assert from 'node:assert/strict';
 * import { init, hull } from 'pitsil';
 * await init();
 * // A tetrahedron and a point inside it.
 * const xyz = new Float64Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.1, 0.1, 0.1]);
 * assert.deepEqual(Array.from(hull(xyz)), [0, 1, 2, 3]);
 * ```
 */
export function hull(xyz: Xyz): Uint32Array;
/**
 * Reads a point-cloud file's bytes with the CLI's readers; the format comes from the extension.
 *
 * @example
 * ```js
 * import assert from 'node:assert/strict';
 * import { init, readCloud } from 'pitsil';
 * await init();
 * const cloud = readCloud('scan.xyz', new TextEncoder().encode('0 0 0\nnan 1 1\n1 2 3\n'));
 * assert.equal(cloud.count, 2); // the record with NaN is dropped...
 * assert.deepEqual(Array.from(cloud.fileIndices), [0, 2]); // ...and the file's numbering kept
 * assert.equal(cloud.up, 'y');
 * assert.throws(() => readCloud('scan.foo', new Uint8Array([1])), /unknown/);
 * ```
 */
export function readCloud(fileName: string, bytes: Uint8Array): LoadedCloud;
/**
 * The preview subsample of `n` points: ceil(n / factor) ascending indices, the same for every viewpoint.
 *
 * @example
 * ```js
 * import assert from 'node:assert/strict';
 * import { init, previewIndices } from 'pitsil';
 * await init();
 * const sub = previewIndices(1000, 16, 7);
 * assert.equal(sub.length, 63);
 * assert.deepEqual(previewIndices(1000, 16, 7), sub); // the same for every call and view
 * ```
 */
export function previewIndices(n: number, factor: number, seed?: number | bigint | string): Uint32Array;
/**
 * The cloud's noise at two scales, `[ratio, coarseRatio]`, which the automatic γv and pit levels
 * read. A preview subsample reduced on its own passes the full cloud's as `subsampleOf`.
 *
 * @example
 * ```js
 * import assert from 'node:assert/strict';
 * import { init, noiseScale, previewIndices, reduce } from 'pitsil';
 * await init();
 * // A bumpy sphere of 16,000 points and its 1/16 preview, reduced on its own.
 * const n = 16000, xyz = new Float64Array(3 * n);
 * for (let i = 0; i < n; i++) {
 *   const t = i * 2.399963, z = 1 - 2 * (i + 0.5) / n, r = Math.sqrt(1 - z * z) * (1 + 0.05 * Math.sin(7 * t));
 *   xyz.set([r * Math.cos(t), r * Math.sin(t), z], 3 * i);
 * }
 * const sub = previewIndices(n, 16);
 * const subXyz = new Float64Array(3 * sub.length);
 * sub.forEach((i, k) => subXyz.set(xyz.subarray(3 * i, 3 * i + 3), 3 * k));
 * const [ratio, coarseRatio] = noiseScale(xyz);
 * assert.ok(ratio >= 0 && coarseRatio >= 0);
 * const preview = reduce(subXyz, [0, 0, 5], { subsampleOf: { noiseScale: [ratio, coarseRatio], factor: n / sub.length } });
 * assert.ok(preview.selectedIndices.length > 0);
 * assert.throws(() => reduce(subXyz, [0, 0, 5], { subsampleOf: { noiseScale: [ratio, coarseRatio], factor: 0.5 } }), /factor of at least 1/);
 * ```
 */
export function noiseScale(xyz: Xyz): [number, number];
/**
 * The core's default options (what `pitsil reduce` uses without flags).
 *
 * @example
 * ```js
 * import assert from 'node:assert/strict';
 * import { init, defaultOptions } from 'pitsil';
 * await init();
 * const o = defaultOptions();
 * assert.deepEqual(o.pitE, [0.01, 0.002, 0.001]);
 * assert.equal(o.gammaV, 'auto');
 * ```
 */
export function defaultOptions(): DefaultOptions;

/** The core's default options, in the shape `reduce` takes. */
export interface DefaultOptions {
  seed: number;
  gammaV: number | 'auto';
  pitE: number[];
  tones: number[];
  silE: number[];
  silTones: number[];
  range: boolean;
}
