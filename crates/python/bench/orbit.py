#!/usr/bin/env python3
"""A camera orbiting one cloud: pitsil.reduce per view against one pitsil.Reducer, in one process.

    python crates/python/bench/orbit.py [FILE] [--views 9] [--step 2] [--factor 16]

Default FILE: ../shared/data/extra/stanford_dragon_vrip.ply.gz (437,645 points). The views are
the CLI's default view (1.5 bounding-box diagonals in front, +Z) turned about the vertical axis
through the box centre by STEP degrees each, default options. Per view, in the same loop:
``pitsil.reduce`` (a new call: the points converted and checked, duplicates merged, noise
measured, buffers allocated), ``Reducer.reduce`` (all of that kept from the previous view) and
``Reducer.preview`` (the 1/FACTOR subsample's reducer kept likewise). The first view of the
reducer pays what is kept, so it is left out of its median. Prints medians and the ratio, and
checks that the reducer's selections equal reduce's.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

import pitsil

ROOT = Path(__file__).resolve().parents[3]
DEFAULT = ROOT.parent / "shared" / "data" / "extra" / "stanford_dragon_vrip.ply.gz"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file", nargs="?", default=str(DEFAULT))
    ap.add_argument("--views", type=int, default=9)
    ap.add_argument("--step", type=float, default=2.0)
    ap.add_argument("--factor", type=int, default=16)
    a = ap.parse_args()
    pts = pitsil.read(a.file).points
    pts = pts[np.isfinite(pts).all(axis=1)]
    lo, hi = pts.min(0), pts.max(0)
    centre = (lo + hi) / 2
    eye0 = np.array(pitsil.view_point(pts)) - centre
    reducer = pitsil.Reducer(pts)
    times = {"reduce": [], "Reducer.reduce": [], "Reducer.preview": []}
    for k in range(a.views):
        t = math.radians(a.step * k)
        x, z = eye0[0] * math.cos(t) + eye0[2] * math.sin(t), -eye0[0] * math.sin(t) + eye0[2] * math.cos(t)
        eye = tuple(centre + np.array([x, eye0[1], z]))
        t0 = time.perf_counter()
        full = pitsil.reduce(pts, eye)
        t1 = time.perf_counter()
        kept = reducer.reduce(eye)
        t2 = time.perf_counter()
        reducer.preview(eye, factor=a.factor)
        t3 = time.perf_counter()
        assert np.array_equal(full.selected, kept.selected), f"view {k}: the reducer differs"
        times["reduce"].append(t1 - t0)
        if k > 0:
            times["Reducer.reduce"].append(t2 - t1)
            times["Reducer.preview"].append(t3 - t2)
    med = {k: statistics.median(v) * 1000 for k, v in times.items()}
    print(f"{len(pts):,} points, {a.views} views {a.step:g} degrees apart, medians (ms):")
    print("| call | median | vs reduce |")
    print("|---|---:|---:|")
    for k, v in med.items():
        print(f"| `{k}` | {v:.1f} | {med['reduce'] / v:.2f}x |")


if __name__ == "__main__":
    main()
