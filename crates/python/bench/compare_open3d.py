#!/usr/bin/env python3
"""pitsil.hpr against Open3D's hidden_point_removal, in one process, on the same points.

    python crates/python/bench/compare_open3d.py [FILE] [--runs 7] [--radii 100,1000]

Default FILE: ../shared/data/extra/stanford_dragon_vrip.ply.gz (437,645 points). The camera is
the CLI's default view (1.5 bounding-box diagonals in front, +Z); R is given in bounding-box
diagonals. Each call is timed with time.perf_counter (the input arrays are built beforehand, so
the times are the calls alone: Open3D's spherical flip + qhull + index map, pitsil's input check
+ copy + flip + exact hull). Prints a Markdown table of medians, the ratio, and the agreement
(pitsil finds every point Open3D finds; "extra" are the hull vertices qhull drops).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import open3d as o3d

import pitsil

ROOT = Path(__file__).resolve().parents[3]
DEFAULT = ROOT.parent / "shared" / "data" / "extra" / "stanford_dragon_vrip.ply.gz"


def median_time(f, runs: int):
    """Median wall time of `runs` calls of f (after one warm-up call) and f's last result."""
    out = f()
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main(argv) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("file", nargs="?", default=str(DEFAULT))
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--radii", default="100,1000", help="flipping radii in bounding-box diagonals")
    a = ap.parse_args(argv)
    pts = pitsil.read(a.file).points
    pts = pts[np.isfinite(pts).all(axis=1)]
    cam = pitsil.view_point(pts)
    diag = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    print(f"{Path(a.file).name}: {len(pts):,} points, camera = default view, {a.runs} runs each, "
          f"open3d {o3d.__version__}, {os.cpu_count()} cpus")
    print()
    print("| R (diagonals) | Open3D hidden_point_removal | pitsil.hpr(radius=R) | ratio | Open3D points | pitsil points (extra) | Open3D ⊆ pitsil |")
    print("|---|---|---|---|---|---|---|")
    worst = float("inf")
    for d in (float(x) for x in a.radii.split(",")):
        radius = d * diag
        t_o3d, (_, theirs) = median_time(lambda: pcd.hidden_point_removal(list(cam), radius), a.runs)
        t_ours, ours = median_time(lambda: pitsil.hpr(pts, cam, radius=radius), a.runs)
        theirs = np.unique(np.asarray(theirs, dtype=np.int64))
        subset = bool(np.isin(theirs, ours).all())
        extra = len(np.setdiff1d(ours, theirs))
        ratio = t_o3d / t_ours
        worst = min(worst, ratio)
        print(f"| {d:g} | {t_o3d * 1e3:.0f} ms | {t_ours * 1e3:.0f} ms | {ratio:.1f}x | {len(theirs):,} | "
              f"{len(ours):,} (+{extra}) | {'yes' if subset else 'NO'} |")
    print()
    print(f"slowest ratio: {worst:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
