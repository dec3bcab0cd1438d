#!/usr/bin/env python3
"""Whole-process time of `pitsil hull` started right after a qhull run, for several binaries.

Usage: python3 benches/scripts/after_qhull.py [--runs 10] [--gap qhull|none] BINARY [BINARY ...]

The comparison script (compare_hull.py) starts pitsil right after an in-process
scipy.spatial.ConvexHull of the same points; on a VM whose freed memory goes back to the host,
the pages a process faults in then cost more than when pitsil runs back to back. This script
isolates that effect: it writes the 500k thin shell of compare_hull.py, then for each round runs
every binary once (`pitsil hull shell.ply --indices out.txt`), each followed by a qhull of the
shell (`--gap qhull`, the default) or by nothing (`--gap none`), and prints each binary's
median and minimum wall time. Needs numpy and scipy.
"""
import argparse, os, shutil, statistics, sys, tempfile, time

sys.path.insert(0, os.path.dirname(__file__))
import numpy as np
from scipy.spatial import ConvexHull
from compare_hull import thin_shell, write_ply


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--gap", choices=["qhull", "none"], default="qhull")
    ap.add_argument("binaries", nargs="+")
    a = ap.parse_args()
    pts = thin_shell(500_000, np.random.default_rng(20261214))
    tmp = tempfile.mkdtemp(prefix="pitsil-after-qhull-")
    ply, out = os.path.join(tmp, "shell.ply"), os.path.join(tmp, "out.txt")
    write_ply(ply, pts)
    times = {b: [] for b in a.binaries}
    for _ in range(a.runs):
        for b in a.binaries:
            argv = [b, "hull", ply, "--indices", out]
            t = time.perf_counter()
            pid = os.posix_spawn(argv[0], argv, os.environ)
            _, status = os.waitpid(pid, 0)
            times[b].append(time.perf_counter() - t)
            if os.waitstatus_to_exitcode(status) != 0:
                sys.exit(f"{b} failed")
            if a.gap == "qhull":
                ConvexHull(pts)
    for b in a.binaries:
        print(f"{b}: median {statistics.median(times[b]):.4f} s, min {min(times[b]):.4f} s ({a.runs} runs, after {a.gap})")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
