// Shared by the main module (index.js) and the pool's worker (worker.js): argument checks and
// the conversion between plain JS values and the wasm bindings (pitsil.js). Not exported by the
// package.
import { Cloud, Options } from './pitsil.js';

/** The keys of the options object of `reduce`. */
const REDUCE_KEYS = ['seed', 'gammaV', 'pitE', 'tones', 'silE', 'silTones', 'range', 'subsampleOf'];

/** Throws unless `o` is undefined or an object whose keys are all in `keys`. */
export function checkKeys(what, o, keys) {
  if (o === undefined) return {};
  if (o === null || typeof o !== 'object' || Array.isArray(o)) {
    throw new Error(`${what} must be an object, not ${describe(o)}`);
  }
  for (const k of Object.keys(o)) {
    if (!keys.includes(k)) throw new Error(`${what}: unknown option "${k}" (the options are ${keys.join(', ')})`);
  }
  return o;
}

function describe(v) {
  if (v === null) return 'null';
  if (Array.isArray(v)) return 'an array';
  if (ArrayBuffer.isView(v)) return `a ${v.constructor.name}`;
  return typeof v === 'object' ? `a ${v.constructor ? v.constructor.name : 'object'}` : `${typeof v} ${String(v)}`;
}

/** `[x, y, z]` (any array-like) or `{ x, y, z }` (a three.js Vector3) as three finite numbers. */
export function viewpointOf(v) {
  const xyz = v !== null && typeof v === 'object' && !(Symbol.iterator in v) && 'x' in v
    ? [v.x, v.y, v.z]
    : v;
  if (!xyz || xyz.length !== 3 || ![0, 1, 2].every((i) => typeof xyz[i] === 'number' && Number.isFinite(xyz[i]))) {
    throw new Error(`viewpoint must be [x, y, z] (or {x, y, z}) with three finite numbers, not ${describe(v)}${Array.isArray(v) ? ` [${v.join(', ')}]` : ''}`);
  }
  return [xyz[0], xyz[1], xyz[2]];
}

/** `xyz` if it is a Float64Array or Float32Array (x, y, z interleaved), else throws. */
export function checkXyz(xyz) {
  if (!(xyz instanceof Float64Array || xyz instanceof Float32Array)) {
    throw new Error(`xyz must be a Float64Array or Float32Array of interleaved x, y, z, not ${describe(xyz)}`);
  }
  return xyz;
}

/** A wasm Cloud of `xyz` (float32 is widened exactly); free it after use. */
export function cloudOf(xyz) {
  return checkXyz(xyz) instanceof Float64Array ? Cloud.fromF64(xyz) : Cloud.fromF32(xyz);
}

function numbers(name, v) {
  if (!(Array.isArray(v) || ArrayBuffer.isView(v))) throw new Error(`options.${name} must be an array of numbers, not ${describe(v)}`);
  const out = Float64Array.from(v);
  const bad = out.findIndex((x) => !Number.isFinite(x));
  if (bad >= 0) throw new Error(`options.${name}[${bad}] is ${String(v[bad])}, not a finite number`);
  return out;
}

/**
 * Tones for `n` levels when only the divisors are given, as the CLI does: the core's default
 * tones, continued by halving (1, 0.5, 0.25, ...).
 */
function defaultTones(coreTones, n) {
  return Float64Array.from({ length: n }, (_, j) => (j < coreTones.length ? coreTones[j] : 0.5 ** j));
}

/** The seed as a BigInt in [0, 2^64): a number, a BigInt or a decimal string. */
export function seedOf(seed) {
  let s;
  if (typeof seed === 'bigint') s = seed;
  else if (typeof seed === 'number' && Number.isSafeInteger(seed)) s = BigInt(seed);
  else if (typeof seed === 'string' && /^\d+$/.test(seed)) s = BigInt(seed);
  if (s === undefined || s < 0n || s >= 1n << 64n) {
    throw new Error(`options.seed must be an integer from 0 to 2^64-1 (a number, BigInt or decimal string), not ${typeof seed} ${String(seed)}`);
  }
  return s;
}

/** A validated wasm Options from the plain options object of `reduce`; free it after use. */
export function optionsOf(options) {
  const o = checkKeys('options', options, REDUCE_KEYS);
  const opts = new Options();
  try {
    const g = o.gammaV;
    if (g === undefined || g === null || g === 'auto') opts.setGammaV(undefined);
    else if (typeof g === 'number') opts.setGammaV(g);
    else throw new Error(`options.gammaV must be a number < 0 or "auto", not ${describe(g)}`);
    if (o.pitE !== undefined || o.tones !== undefined) {
      const e = o.pitE === undefined ? opts.pitE : numbers('pitE', o.pitE);
      opts.setPitLevels(e, o.tones === undefined ? defaultTones(opts.pitTones, e.length) : numbers('tones', o.tones));
    }
    if (o.silE !== undefined || o.silTones !== undefined) {
      const s = o.silE === undefined ? opts.silE : numbers('silE', o.silE);
      opts.setSilLevels(s, o.silTones === undefined ? defaultTones(opts.silTones, s.length) : numbers('silTones', o.silTones));
    }
    opts.setSeed(seedOf(o.seed === undefined ? 0 : o.seed));
    if (o.range !== undefined && typeof o.range !== 'boolean') throw new Error(`options.range must be true or false, not ${describe(o.range)}`);
    opts.setRange(o.range === true);
    if (o.subsampleOf !== undefined && o.subsampleOf !== null) {
      const of = checkKeys('options.subsampleOf', o.subsampleOf, ['noiseScale', 'factor']);
      const ns = of.noiseScale === undefined ? undefined : numbers('subsampleOf.noiseScale', of.noiseScale);
      if (!ns || ns.length !== 2) throw new Error(`options.subsampleOf.noiseScale must be [ratio, coarseRatio] (noiseScale() of the full cloud), not ${describe(of.noiseScale)}`);
      if (typeof of.factor !== 'number') throw new Error(`options.subsampleOf.factor must be a number >= 1 (full points per subsample point), not ${describe(of.factor)}`);
      opts.setSubsampleOf(ns[0], ns[1], of.factor);
    }
    opts.validate();
    return opts;
  } catch (e) {
    opts.free();
    throw e;
  }
}

/** The plain result of a wasm Reduction (copies; the Reduction can be freed). */
export function reductionOf(r) {
  return {
    selectedIndices: r.selectedIndices,
    visible: r.visible,
    pitLevel: r.pitLevel,
    silLevel: r.silLevel,
    gammaV: r.gammaV,
    labels: r.labels,
    visibleCount: r.visibleCount,
    pitCounts: Array.from(r.pitCounts),
    silCounts: Array.from(r.silCounts),
    pitKept: Array.from(r.pitKept),
    silKept: Array.from(r.silKept),
  };
}

/**
 * Makes one wasm object per function of `makers`, runs `fn` on them and frees them afterwards
 * (wasm objects live outside the garbage collector), also when a maker or `fn` throws.
 */
export function using(makers, fn) {
  const made = [];
  try {
    for (const make of makers) made.push(make());
    return fn(...made);
  } finally {
    for (const v of made) v.free();
  }
}
