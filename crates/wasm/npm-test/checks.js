// The checks of the installed package, shared by the Node run (node-test.mjs) and the page
// (app.js, bundled by esbuild and loaded without a bundler). `expected` comes from the CLI
// (expected.json, written by test-npm.sh): `pitsil reduce / visible / hull --indices`.

/** Records the outcome of named checks; `done()` gives [{ name, ok, error }]. */
export function recorder(prefix) {
  const results = [];
  return {
    async check(name, fn) {
      try {
        await fn();
        results.push({ name: `${prefix}: ${name}`, ok: true });
      } catch (e) {
        results.push({ name: `${prefix}: ${name}`, ok: false, error: String((e && e.stack) || e) });
      }
    },
    results,
  };
}

export function assert(cond, what) {
  if (!cond) throw new Error(`assertion failed: ${what}`);
}

/** Throws unless the arrays are equal (reports the first difference). */
export function sameArray(got, want, what) {
  const g = Array.from(got), w = Array.from(want);
  if (g.length !== w.length) throw new Error(`${what}: ${g.length} entries, expected ${w.length}`);
  const i = g.findIndex((v, k) => !Object.is(v, w[k]));
  if (i >= 0) throw new Error(`${what}: entry ${i} is ${g[i]}, expected ${w[i]}`);
}

/** Throws unless `fn()` throws an Error whose message matches `re`. */
export function throwsError(fn, re, what) {
  let err;
  try { fn(); } catch (e) { err = e; }
  if (!(err instanceof Error)) throw new Error(`${what}: threw ${err === undefined ? 'nothing' : typeof err}, expected an Error`);
  if (!re.test(err.message)) throw new Error(`${what}: message "${err.message}" does not match ${re}`);
}

/** Throws unless the promise rejects with an error named `name`. */
export async function rejectsWith(promise, name, what) {
  let err;
  try { await promise; } catch (e) { err = e; }
  if (!err) throw new Error(`${what}: resolved, expected a rejection (${name})`);
  if (err.name !== name) throw new Error(`${what}: rejected with ${err.name}: ${err.message}, expected ${name}`);
}

const toFile = (cloud, indices) => Uint32Array.from(indices, (i) => cloud.fileIndices[i]);

/** The main module's checks: results equal the CLI's, errors are Errors with the core's messages. */
export async function apiChecks(api, bytes, expected, { check }) {
  const { reduce, hpr, hull, readCloud, previewIndices, defaultOptions } = api;
  const cloud = readCloud(expected.file, bytes);
  const pos = cloud.positions;
  await check('readCloud reads the file like the CLI', () => {
    assert(pos instanceof Float64Array && pos.length === 3 * cloud.count, 'positions is a Float64Array of 3 * count');
    assert(cloud.count === expected.points, `count ${cloud.count} = the CLI's ${expected.points}`);
    assert(cloud.fileIndices instanceof Uint32Array && cloud.fileIndices.length === cloud.count, 'fileIndices');
    assert(cloud.format === 'ply' && cloud.records >= cloud.count, 'format and records');
  });
  for (const c of expected.reduce) {
    await check(`reduce from ${c.viewpoint} with ${JSON.stringify(c.options)} equals pitsil reduce`, () => {
      const r = reduce(pos, c.viewpoint, c.options);
      assert(r.selectedIndices instanceof Uint32Array, 'selectedIndices is a Uint32Array');
      for (const k of ['visible', 'pitLevel', 'silLevel']) assert(r[k] instanceof Uint8Array && r[k].length === cloud.count, `${k} is a Uint8Array per point`);
      assert(typeof r.gammaV === 'number' && r.gammaV < 0, 'gammaV < 0');
      sameArray(toFile(cloud, r.selectedIndices), c.indices, 'selected file indices');
      assert(r.selectedIndices.length < r.visibleCount && r.visibleCount < cloud.count, 'a strict selection of V, a strict subset');
      if (c.options.gammaV !== undefined) assert(r.gammaV === c.options.gammaV, 'the fixed gammaV is used');
      if (Float32Array.from(pos).every((v, i) => v === pos[i])) {
        sameArray(reduce(Float32Array.from(pos), c.viewpoint, c.options).selectedIndices, r.selectedIndices, 'Float32Array input');
      }
    });
  }
  await check('hpr equals pitsil visible (automatic gamma and spherical flipping)', () => {
    const v = expected.visible;
    sameArray(toFile(cloud, hpr(pos, v.viewpoint)), v.auto, 'hpr, automatic gamma');
    sameArray(toFile(cloud, hpr(pos, { x: v.viewpoint[0], y: v.viewpoint[1], z: v.viewpoint[2] }, { radius: v.radius })), v.flip, 'hpr, radius');
    throwsError(() => hpr(pos, v.viewpoint, { gamma: -1e-3, radius: 1 }), /not both/, 'gamma and radius');
    throwsError(() => hpr(pos, v.viewpoint, { gamma: 0.5 }), /gamma < 0/, 'gamma > 0');
  });
  await check('hull equals pitsil hull --indices', () => {
    sameArray(toFile(cloud, hull(pos)), expected.hull, 'hull vertices');
  });
  await check('defaultOptions are the defaults of reduce', () => {
    const d = defaultOptions();
    const c = expected.reduce[0];
    sameArray(reduce(pos, c.viewpoint, { ...d, seed: c.options.seed }).selectedIndices,
      reduce(pos, c.viewpoint, { seed: c.options.seed }).selectedIndices, 'defaults');
    assert(d.gammaV === 'auto' && d.pitE.length === d.tones.length, 'shape');
  });
  await check('previewIndices: ceil(n / factor) ascending indices', () => {
    const p = previewIndices(1000, 7, 3n);
    assert(p instanceof Uint32Array && p.length === 143, `length ${p.length}`);
    assert(p.every((v, i) => i === 0 || v > p[i - 1]) && p[p.length - 1] < 1000, 'ascending, in range');
    sameArray(previewIndices(1000, 7, 3), p, 'number seed = BigInt seed');
  });
  await check('bad input throws an Error with the core\'s message', () => {
    const vp = expected.reduce[0].viewpoint;
    throwsError(() => reduce(new Float64Array(4), vp), /not a multiple of 3/, 'length');
    throwsError(() => reduce([0, 0, 0], vp), /Float64Array or Float32Array/, 'plain array');
    throwsError(() => reduce(pos, [0, 0]), /viewpoint must be/, 'viewpoint');
    throwsError(() => reduce(pos, vp, { gammaV: 0.5 }), /gamma-v must be a finite number < 0/, 'gammaV > 0');
    throwsError(() => reduce(pos, vp, { gama: -1 }), /unknown option "gama"/, 'unknown option');
    throwsError(() => reduce(pos, vp, { pitE: [0.1, 0.2], tones: [1] }), /2 pit divisors but 1 tones/, 'tones');
    throwsError(() => reduce(pos, vp, { seed: -1 }), /seed must be an integer/, 'seed');
    throwsError(() => reduce(new Float64Array(12), vp), /./, 'four equal points');
    throwsError(() => readCloud('broken.ply', new TextEncoder().encode('ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n')), /broken\.ply/, 'bad file');
    throwsError(() => readCloud('a.las', new Uint8Array(4)), /las/i, 'LAS');
  });
  return cloud;
}

/** The pool's checks (browser): equal to reduce, cancellation, errors. */
export async function poolChecks(api, Pool, cloud, expected, { check }) {
  const pos = cloud.positions;
  // splitFrom 0: the cloud (about 36k points) is reduced in pieces, as a large one would be.
  const pool = new Pool({ size: 3, splitFrom: 0 });
  try {
    await check('pool.load rejects bad points with the core\'s message, then loads good ones', async () => {
      let err;
      try { await pool.load(new Float64Array(4)); } catch (e) { err = e; }
      assert(err instanceof Error && /not a multiple of 3/.test(err.message), `error ${err}`);
      await rejectsWith(pool.reduce([0, 0, 1]), 'Error', 'a reduction with no cloud loaded');
      const loading = pool.load(pos);
      assert(pool.loaded === loading, 'pool.loaded is the latest load');
      assert((await loading).count === cloud.count, 'count');
    });
    const [c0, c1] = expected.reduce;
    await check('pool.reduce equals reduce and pitsil reduce', async () => {
      const want = api.reduce(pos, c0.viewpoint, c0.options);
      const steps = [];
      const r = await pool.reduce(c0.viewpoint, c0.options, { onProgress: (done, total) => steps.push(`${done}/${total}`) });
      sameArray(toFile(cloud, r.selectedIndices), c0.indices, 'selected file indices');
      for (const k of ['selectedIndices', 'visible', 'pitLevel', 'silLevel', 'labels']) sameArray(r[k], want[k], k);
      assert(r.gammaV === want.gammaV, 'gammaV');
      assert(steps[0] === `0/${steps.length - 1}` && steps[steps.length - 1] === `${steps.length - 1}/${steps.length - 1}`, `progress ${steps}`);
      assert(r.timings.mode === 'split' && r.timings.jobs.length === steps.length - 3 && r.timings.wallMs > 0, 'timings');
      assert(r.timings.viewMs.length === 3 && new Set(r.timings.jobs.map((j) => j.worker)).size > 1, 'the jobs ran on several workers');
    });
    await check('a small cloud is reduced whole in one worker, equal to reduce', async () => {
      const whole = new Pool({ size: 2 });
      try {
        await whole.load(pos);
        const want = api.reduce(pos, c1.viewpoint, c1.options);
        const r = await whole.reduce(c1.viewpoint, c1.options);
        for (const k of ['selectedIndices', 'visible', 'pitLevel', 'silLevel', 'labels']) sameArray(r[k], want[k], k);
        assert(r.timings.mode === 'whole' && r.timings.reduceMs > 0, `timings ${JSON.stringify(r.timings)}`);
      } finally {
        whole.terminate();
      }
      throwsError(() => new Pool({ splitFrom: -1 }), /splitFrom must be a number/, 'a bad splitFrom');
    });
    await check('a reduction cancelled mid-way rejects with AbortError, never resolves; the next one is right', async () => {
      const controller = new AbortController();
      let resolved = false;
      const restarts = pool.restarts;
      const p = pool.reduce(c0.viewpoint, c0.options, {
        signal: controller.signal,
        onProgress: (done) => { if (done === 2) controller.abort(); }, // first job done, the others running
      });
      p.then(() => { resolved = true; }, () => {});
      await rejectsWith(p, 'AbortError', 'cancelled reduction');
      assert(pool.restarts > restarts, `the busy workers were replaced (restarts ${pool.restarts})`);
      const r = await pool.reduce(c1.viewpoint, c1.options);
      sameArray(toFile(cloud, r.selectedIndices), c1.indices, 'the next reduction');
      await new Promise((res) => setTimeout(res, 50));
      assert(!resolved, 'the cancelled reduction resolved');
    });
    await check('cancelled before it starts, or while queued: rejects; the others resolve', async () => {
      const aborted = AbortSignal.abort();
      await rejectsWith(pool.reduce(c0.viewpoint, c0.options, { signal: aborted }), 'AbortError', 'already aborted');
      const controller = new AbortController();
      const first = pool.reduce(c1.viewpoint, c1.options);
      const queued = pool.reduce(c0.viewpoint, c0.options, { signal: controller.signal });
      controller.abort();
      await rejectsWith(queued, 'AbortError', 'queued reduction');
      sameArray(toFile(cloud, (await first).selectedIndices), c1.indices, 'the first reduction');
    });
    await check('live-mode pattern: each view aborts the previous one; the last is right', async () => {
      let controller = null;
      const all = [];
      for (let k = 0; k < 5; k++) {
        if (controller) controller.abort();
        controller = new AbortController();
        const c = k % 2 ? c1 : c0;
        all.push(pool.reduce(c.viewpoint, c.options, { signal: controller.signal }).then((r) => ({ r, c }), (e) => ({ e })));
        await new Promise((res) => setTimeout(res, 5 * k));
      }
      const outcomes = await Promise.all(all);
      outcomes.slice(0, -1).forEach((o, k) => assert(o.e && o.e.name === 'AbortError', `view ${k} was aborted (${o.e ? o.e.name : 'resolved'})`));
      const last = outcomes[outcomes.length - 1];
      assert(last.r, `the last view resolved (${last.e})`);
      sameArray(toFile(cloud, last.r.selectedIndices), last.c.indices, 'the last view');
    });
    await check('bad options reject with the core\'s message', async () => {
      let err;
      try { await pool.reduce(c0.viewpoint, { gammaV: 0.5 }); } catch (e) { err = e; }
      assert(err instanceof Error && /gamma-v must be a finite number < 0/.test(err.message), `error ${err}`);
      const r = await pool.reduce(c1.viewpoint, c1.options);
      sameArray(toFile(cloud, r.selectedIndices), c1.indices, 'after an error');
    });
  } finally {
    pool.terminate();
  }
  await check('a terminated pool rejects', async () => {
    let err;
    try { await pool.reduce(expected.reduce[0].viewpoint); } catch (e) { err = e; }
    assert(err instanceof Error && /terminated/.test(err.message), `error ${err}`);
  });
}
