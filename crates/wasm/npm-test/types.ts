// Type-checked by `tsc --noEmit` against the installed package's .d.ts (never run).
import { init, reduce, hpr, hull, readCloud, previewIndices, defaultOptions, type Reduction, type ReduceOptions } from 'pitsil';
import { Pool, type PoolReduction } from 'pitsil/pool';

export async function use(bytes: Uint8Array, camera: { x: number; y: number; z: number }): Promise<number> {
  await init();
  await init(new URL('https://example.org/pitsil_bg.wasm'));
  const cloud = readCloud('bunny.ply', bytes);
  const xyz: Float64Array = cloud.positions;
  const options: ReduceOptions = { seed: 7n, gammaV: 'auto', pitE: [0.01, 0.002], tones: [1, 0.5], range: false };
  const r: Reduction = reduce(xyz, [0, 0, 1], options);
  const selected: Uint32Array = r.selectedIndices;
  const visible: Uint8Array = r.visible;
  const pits: Uint8Array = r.pitLevel;
  const sils: Uint8Array = r.silLevel;
  const g: number = r.gammaV;
  const f32 = reduce(new Float32Array(xyz), camera, { seed: 1 });
  const v: Uint32Array = hpr(xyz, [1, 2, 3], { gamma: -1e-3 });
  const flip: Uint32Array = hpr(xyz, [1, 2, 3], { radius: 10 });
  const h: Uint32Array = hull(xyz);
  const p: Uint32Array = previewIndices(cloud.count, 8, 1);
  const fi: Uint32Array = cloud.fileIndices;
  const d = defaultOptions();
  reduce(xyz, [0, 0, 1], d);
  const pool = new Pool({ size: 2 });
  await pool.load(xyz);
  const controller = new AbortController();
  const pr: PoolReduction = await pool.reduce([0, 0, 1], options, { signal: controller.signal, onProgress: (done, total, what) => console.log(done, total, what) });
  const ms: number = pr.timings.wallMs;
  pool.terminate();
  // @ts-expect-error: a viewpoint has three coordinates
  reduce(xyz, [0, 0]);
  // @ts-expect-error: plain arrays are not taken
  reduce([0, 0, 0], [0, 0, 1]);
  // @ts-expect-error: unknown option
  reduce(xyz, [0, 0, 1], { gama: -1 });
  // @ts-expect-error: readCloud takes bytes
  readCloud('a.ply', 'text');
  return selected.length + visible.length + pits.length + sils.length + g + f32.gammaV + v.length + flip.length + h.length + p.length + fi.length + ms;
}
