#!/usr/bin/env python3
"""pitsil hull vs qhull (scipy.spatial.ConvexHull) on the same inputs, in the same run.

Usage: python3 benches/scripts/compare_hull.py [--pitsil target/release/pitsil] [--repeat 3] [--only shell,sphere,cube]

For each input it writes a binary little-endian PLY of float64 x,y,z, times the whole
`pitsil hull IN --indices OUT` process (spawn to exit, no timing wrapper; median of --repeat
runs, single thread: the hull has no threads), times scipy's ConvexHull on the same array
in-process (median; runs alternate), checks that both give the same vertex set, prints the
speed-up (the median over run pairs of qhull's time over pitsil's: a pair runs back to back, on
the same machine state) and the ratio of the medians, and reports pitsil's peak memory (max
RSS, from one more run under /usr/bin/time) per point.
Needs numpy and scipy (pip install numpy scipy).
"""
import argparse, os, shutil, statistics, subprocess, sys, tempfile, time
import numpy as np
from scipy.spatial import ConvexHull


def thin_shell(n, rng):
    p = rng.uniform(1.0, 3.0, size=(n, 3))
    r = np.linalg.norm(p, axis=1, keepdims=True)
    q = p * r ** (-1e-5 - 1.0)
    return np.vstack([q, np.zeros((1, 3))])


def sphere(n, rng):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def cube(n, rng):
    return rng.uniform(-1.0, 1.0, size=(n, 3))


CASES = {
    "shell": ("500k uniform in [1,3]^3 inverted (gamma=-1e-5) + origin", lambda r: thin_shell(500_000, r), 10.0),
    "sphere": ("1M on the unit sphere", lambda r: sphere(1_000_000, r), 5.0),
    "cube": ("1M uniform in a cube", lambda r: cube(1_000_000, r), 1.0),
}


def write_ply(path, pts):
    with open(path, "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(pts))
        f.write(b"property double x\nproperty double y\nproperty double z\nend_header\n")
        f.write(np.ascontiguousarray(pts, dtype="<f8").tobytes())


def run_timed(argv):
    """Wall seconds of the process argv alone (posix_spawn to reap, output discarded, no timing
    wrapper)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    err = tempfile.TemporaryFile()
    actions = [(os.POSIX_SPAWN_DUP2, devnull, 1), (os.POSIX_SPAWN_DUP2, err.fileno(), 2)]
    t = time.perf_counter()
    pid = os.posix_spawn(argv[0], argv, os.environ, file_actions=actions)
    _, status = os.waitpid(pid, 0)
    wall = time.perf_counter() - t
    os.close(devnull)
    err.seek(0)
    message = err.read().decode(errors="replace")
    err.close()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"pitsil failed: {message}")
    return wall


def peak_rss(argv):
    """Peak RSS in bytes of the process argv, from one more run under /usr/bin/time (a fork of
    this Python process would report the parent's RSS as its own high-water mark)."""
    p = subprocess.run(["/usr/bin/time", "-f", "%M"] + argv, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"pitsil failed: {p.stderr}")
    return int(p.stderr.strip().splitlines()[-1]) * 1024


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pitsil", default=os.path.join(os.path.dirname(__file__), "../../target/release/pitsil"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", default="shell,sphere,cube")
    a = ap.parse_args()
    rng = np.random.default_rng(20261214)
    tmp = tempfile.mkdtemp(prefix="pitsil-bench-")
    print(f"| input | n | vertices | pitsil hull (process, median) | qhull (scipy, median) | speed-up (median of run pairs) | same set | pitsil peak RSS |")
    print(f"|---|---|---|---|---|---|---|---|")
    ok = True
    for key in a.only.split(","):
        desc, make, target = CASES[key]
        pts = make(rng)
        ply = os.path.join(tmp, key + ".ply")
        out = os.path.join(tmp, key + ".txt")
        write_ply(ply, pts)
        ours, qh = [], []
        argv = [a.pitsil, "hull", ply, "--indices", out]
        rss = peak_rss(argv)
        for _ in range(a.repeat):
            ours.append(run_timed(argv))
            t = time.perf_counter()
            h = ConvexHull(pts)
            qh.append(time.perf_counter() - t)
        mine = np.loadtxt(out, dtype=np.int64, ndmin=1)
        theirs = np.sort(h.vertices)
        same = np.array_equal(np.sort(mine), theirs)
        mo, mq = statistics.median(ours), statistics.median(qh)
        # Each pitsil run and the qhull run right after it see the same machine state (which
        # drifts over seconds here): the median of the pairs' ratios, beside the ratio of medians.
        ratio = statistics.median(q / o for q, o in zip(qh, ours))
        ok &= same and ratio >= target
        print(f"| {desc} | {len(pts):,} | {len(mine):,} | {mo:.3f} s | {mq:.3f} s | {ratio:.1f}x (target {target:g}x; ratio of medians {mq / mo:.1f}x) | {same} | {rss / len(pts):.0f} B/point |")
        sys.stdout.flush()
    shutil.rmtree(tmp, ignore_errors=True)
    print("all targets met" if ok else "some target missed")


if __name__ == "__main__":
    main()
