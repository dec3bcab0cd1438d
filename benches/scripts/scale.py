#!/usr/bin/env python3
"""Time and memory of `pitsil reduce` (defaults) from 1M to 15M points.

Usage: python3 benches/scripts/scale.py [--pitsil target/release/pitsil] [--sizes 1000000,4000000,15000000]

Points are sampled uniformly on the triangles of the full Stanford dragon
(../shared/data/extra/stanford_dragon_vrip.ply.gz) with Gaussian noise of 1e-4 x the diagonal,
written once per size as binary little-endian float32 PLY into a temporary folder (not committed),
then reduced with `/usr/bin/time -v`, viewpoint `--view 0,0`. Prints wall time, peak RSS, bytes
per point and the growth against n log n.
"""
import argparse, gzip, math, os, re, shutil, subprocess, sys, tempfile
import numpy as np


def read_mesh(path):
    with gzip.open(path, "rb") as f:
        nv = nf = None
        while True:
            line = f.readline().decode().strip()
            if line.startswith("element vertex"):
                nv = int(line.split()[2])
            elif line.startswith("element face"):
                nf = int(line.split()[2])
            elif line == "end_header":
                break
        v = np.loadtxt(f, max_rows=nv, usecols=(0, 1, 2))
        faces = np.loadtxt(f, max_rows=nf, usecols=(1, 2, 3), dtype=np.int64)
    return v, faces


def sample(v, faces, n, rng):
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    tri = rng.choice(len(faces), size=n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)
    p = (1 - s)[:, None] * a[tri] + (s * (1 - r2))[:, None] * b[tri] + (s * r2)[:, None] * c[tri]
    diag = np.linalg.norm(v.max(0) - v.min(0))
    return p + rng.normal(scale=1e-4 * diag, size=p.shape)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--pitsil", default=os.path.join(here, "../../target/release/pitsil"))
    ap.add_argument("--sizes", default="1000000,4000000,15000000")
    ap.add_argument("--model", default=os.path.join(here, "../../../shared/data/extra/stanford_dragon_vrip.ply.gz"))
    a = ap.parse_args()
    v, faces = read_mesh(a.model)
    rng = np.random.default_rng(15)
    tmp = tempfile.mkdtemp(prefix="pitsil-scale-")
    print("| points | wall | peak RSS | bytes/point | wall / (n log n), relative to the first |")
    print("|---|---|---|---|---|")
    base = None
    for n in map(int, a.sizes.split(",")):
        pts = sample(v, faces, n, rng).astype("<f4")
        path = os.path.join(tmp, f"dragon_{n}.ply")
        with open(path, "wb") as f:
            f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % n)
            f.write(b"property float x\nproperty float y\nproperty float z\nend_header\n")
            f.write(pts.tobytes())
        del pts
        p = subprocess.run(["/usr/bin/time", "-v", a.pitsil, "reduce", path, "--view", "0,0", "-q",
                            "--indices", os.path.join(tmp, "sel.txt")], capture_output=True, text=True)
        if p.returncode:
            sys.exit(p.stderr)
        wall = re.search(r"Elapsed \(wall clock\) time.*: (.*)", p.stderr).group(1)
        parts = [float(x) for x in wall.split(":")]
        secs = parts[-1] + 60 * parts[-2] + (3600 * parts[-3] if len(parts) > 2 else 0)
        rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) * 1024
        nlogn = n * math.log(n)
        if base is None:
            base = secs / nlogn
        print(f"| {n:,} | {secs:.1f} s | {rss / 2**30:.2f} GiB | {rss / n:.0f} | {secs / nlogn / base:.2f} |")
        sys.stdout.flush()
        os.remove(path)
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
