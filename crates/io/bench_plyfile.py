#!/usr/bin/env python3
"""Times Python `plyfile` (numpy) reading and writing the PLY that `examples/ply_speed.rs` wrote.

    pip install plyfile numpy
    cargo run --release -p pitsil-io --example ply_speed -- 10000000 /tmp/ply_speed_io.ply
    python3 crates/io/bench_plyfile.py /tmp/ply_speed_io.ply

Prints the time of each of 3 runs and the median, for reading (the vertex element into a numpy
structured array, then x/y/z as float64 like pitsil-io's positions) and writing it back
(binary little endian, to PATH + ".plyfile.ply").
"""
import statistics
import sys
import time

import numpy as np
from plyfile import PlyData, PlyElement


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else "/tmp/ply_speed_io.ply"
    reads, writes = [], []
    for run in range(1, 4):
        t = time.perf_counter()
        ply = PlyData.read(path)
        v = ply["vertex"].data
        pos = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(np.float64)
        tr = time.perf_counter() - t
        t = time.perf_counter()
        PlyData([PlyElement.describe(v, "vertex")], text=False, byte_order="<").write(
            path + ".plyfile.ply"
        )
        tw = time.perf_counter() - t
        reads.append(tr)
        writes.append(tw)
        print(f"run {run}: read {tr:.3f} s, write {tw:.3f} s ({len(pos)} points)")
    print(f"median: read {statistics.median(reads):.3f} s, write {statistics.median(writes):.3f} s")


if __name__ == "__main__":
    main()
