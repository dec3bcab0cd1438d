// pitsil: hidden point removal, pits and silhouettes of point clouds (Katz & Tal, CVPR 2013),
// compiled to WebAssembly. This module is what browsers and bundlers load; Node loads node.js,
// which differs only in how `init()` finds the .wasm file.
import initWasm, * as wasm from './pitsil.js';
import { checkKeys, cloudOf, optionsOf, reductionOf, seedOf, using, viewpointOf } from './internal.js';

let loading = null;
let ready = false;

/**
 * Loads the WebAssembly module; resolves when the other functions can be called. Without an
 * argument it loads `pitsil_bg.wasm` next to this module (bundlers that understand
 * `new URL(..., import.meta.url)` copy it into their output). `source` may be a URL (or string),
 * a Response, the bytes (ArrayBuffer, typed array) or a compiled WebAssembly.Module. Calling it
 * again returns the first call's promise.
 */
export function init(source) {
  if (!loading) {
    const moduleOrPath = source === undefined ? new URL('./pitsil_bg.wasm', import.meta.url) : source;
    loading = initWasm({ module_or_path: moduleOrPath }).then(() => { ready = true; }, (e) => {
      loading = null;
      throw new Error(`pitsil: could not load the WebAssembly module: ${e && e.message ? e.message : e}`);
    });
  }
  return loading;
}

/** Like `init`, synchronously, from the bytes or a compiled WebAssembly.Module. */
export function initSync(bytesOrModule) {
  wasm.initSync({ module: bytesOrModule });
  ready = true;
  loading = Promise.resolve();
}

function needInit() {
  if (!ready) throw new Error('pitsil: the WebAssembly module is not loaded yet: `await init()` first');
}

/**
 * The reduction of Katz & Tal (the CLI's `pitsil reduce`): the points of `xyz` (x, y, z
 * interleaved) seen from `viewpoint` are thinned to the visible set, its pits and silhouettes.
 */
export function reduce(xyz, viewpoint, options) {
  needInit();
  const [x, y, z] = viewpointOf(viewpoint);
  return using([() => optionsOf(options), () => cloudOf(xyz)], (opts, cloud) =>
    using([() => cloud.reduce(x, y, z, opts)], reductionOf));
}

/**
 * Hidden point removal (the CLI's `pitsil visible`): indices of the points visible from
 * `viewpoint`, ascending. `gamma` (< 0) is the exponent of the exponential inversion (automatic
 * when neither it nor `radius` is given); `radius` selects Katz 2007 spherical flipping.
 */
export function hpr(xyz, viewpoint, options) {
  needInit();
  const [x, y, z] = viewpointOf(viewpoint);
  const o = checkKeys('hpr options', options, ['gamma', 'radius']);
  for (const k of ['gamma', 'radius']) {
    if (o[k] !== undefined && typeof o[k] !== 'number') throw new Error(`hpr options: ${k} must be a number, not ${typeof o[k]}`);
  }
  return using([() => cloudOf(xyz)], (cloud) => cloud.visible(x, y, z, o.gamma, o.radius));
}

/** Indices of the vertices of the exact convex hull of `xyz`, ascending (`pitsil hull --indices`). */
export function hull(xyz) {
  needInit();
  return using([() => cloudOf(xyz)], (cloud) => cloud.hullVertices());
}

/**
 * Reads a point-cloud file's bytes with the CLI's readers (PLY, XYZ/TXT/CSV, PTS, OBJ, OFF, PTX,
 * PCD, KITTI BIN, each optionally gzipped; the format comes from `fileName`'s extension). As the
 * CLI does, records with a non-finite coordinate are dropped: `positions` holds the `count`
 * finite points and `fileIndices[i]` is point i's record number in the file.
 */
export function readCloud(fileName, bytes) {
  needInit();
  if (typeof fileName !== 'string') throw new Error(`readCloud: fileName must be a string, not ${typeof fileName}`);
  if (!(bytes instanceof Uint8Array)) throw new Error(`readCloud(${fileName}): bytes must be a Uint8Array`);
  return using([() => wasm.readCloud(fileName, bytes)], (c) => {
    const fileIndices = c.fileIndices;
    const viewpoint = c.viewpoint;
    return {
      positions: c.finitePositions,
      count: fileIndices.length,
      fileIndices,
      records: c.length,
      format: c.format,
      viewpoint: viewpoint ? [viewpoint[0], viewpoint[1], viewpoint[2]] : null,
      up: c.up,
    };
  });
}

/**
 * The preview subsample of a cloud of `n` points: `ceil(n / factor)` ascending indices (a prefix
 * of a seeded permutation, the same for every viewpoint).
 */
export function previewIndices(n, factor, seed = 0) {
  needInit();
  for (const [k, v] of [['n', n], ['factor', factor]]) {
    if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) throw new Error(`previewIndices: ${k} must be an integer from 0 to 2^32-1, not ${v}`);
  }
  if (factor < 1) throw new Error('previewIndices: factor must be at least 1');
  return wasm.previewIndices(n, factor, seedOf(seed));
}

/**
 * The cloud's noise at two scales, `[ratio, coarseRatio]`, which the automatic γv and pit levels
 * read. A preview subsample reduced on its own (another array, another worker) reads the full
 * cloud's: pass `{ subsampleOf: { noiseScale: noiseScale(xyz), factor: n / m } }` with its
 * options, as the CLI's `--preview` does.
 */
export function noiseScale(xyz) {
  needInit();
  return using([() => cloudOf(xyz)], (cloud) => Array.from(cloud.noiseScale()));
}

/**
 * The core's default options, as a plain object of the shape `reduce` takes (what the CLI uses
 * without flags): `gammaV` is "auto" for the automatic choice.
 */
export function defaultOptions() {
  needInit();
  return using([() => new wasm.Options()], (o) => ({
    seed: 0,
    gammaV: o.gammaV === undefined ? 'auto' : o.gammaV,
    pitE: Array.from(o.pitE),
    tones: Array.from(o.pitTones),
    silE: Array.from(o.silE),
    silTones: Array.from(o.silTones),
    range: false,
  }));
}
