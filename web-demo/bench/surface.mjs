// A seeded noisy surface for the live-mode test and benchmark: n points drawn uniformly on a
// bumpy sphere (three bump frequencies and dimples, so the reduction has pits and silhouettes),
// each pushed along its radius by noise of 0.05% of the radius. Written as binary
// little-endian float32 PLY. The same (n, seed) always gives the same bytes.
import fs from 'node:fs';

/** splitmix64's finalizer on a 32-bit counter: a seeded uniform draw in [0, 1). */
function uniform(seed, i) {
  let z = (BigInt(seed) * 0x9e3779b97f4a7c15n + BigInt(i) * 0xbf58476d1ce4e5b9n) & 0xffffffffffffffffn;
  z = ((z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n) & 0xffffffffffffffffn;
  z = ((z ^ (z >> 27n)) * 0x94d049bb133111ebn) & 0xffffffffffffffffn;
  z ^= z >> 31n;
  return Number(z >> 11n) / 2 ** 53;
}

/** A small fast PRNG (mulberry32) seeded from `uniform(seed, salt)`, for the bulk draws. */
function rng(seed, salt) {
  let a = Math.floor(uniform(seed, salt) * 2 ** 32) >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** The bytes of the binary PLY of the surface with `n` points and `seed`. */
export function noisySurfacePly(n, seed) {
  const head = Buffer.from(`ply\nformat binary_little_endian 1.0\ncomment pitsil test surface n=${n} seed=${seed}\n` +
    `element vertex ${n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n`);
  const body = Buffer.alloc(12 * n);
  const next = rng(seed, 1);
  for (let i = 0; i < n; i++) {
    const z = 2 * next() - 1, t = 2 * Math.PI * next();
    const r = Math.sqrt(1 - z * z);
    const x = r * Math.cos(t), y = r * Math.sin(t);
    const bump = 1 + 0.05 * Math.sin(9 * x) * Math.cos(7 * y) + 0.02 * Math.sin(23 * z + 3 * x)
      - 0.04 * Math.exp(-40 * ((x - 0.3) ** 2 + (y - 0.2) ** 2)) + 0.0005 * (next() + next() + next() - 1.5);
    body.writeFloatLE(x * bump, 12 * i);
    body.writeFloatLE(y * bump, 12 * i + 4);
    body.writeFloatLE(z * bump, 12 * i + 8);
  }
  return Buffer.concat([head, body]);
}

/** Writes the surface to `file` unless a file of that name exists already (same n and seed). */
export function writeNoisySurface(file, n, seed) {
  if (!fs.existsSync(file)) fs.writeFileSync(file, noisySurfacePly(n, seed));
  return file;
}
