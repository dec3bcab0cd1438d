#!/usr/bin/env python3
"""Reduce every point-cloud file of a folder on a Dask cluster, one file per task.

    python dask_batch.py IN_DIR OUT_DIR [--workers N] [--scheduler ADDRESS] [--seed S]

Each file is reduced as ``pitsil reduce FILE`` does without a viewpoint flag: range files (E57
scans with poses, PTX, organized PCD with a viewpoint) in range mode from their sensors, each
scan from its own sensor with seed + scan number; other files from the default view
(``--view 0,0,1.5``). Invalid records (NaN) are skipped and never selected. The selected
indices (0-based record positions in the file, ascending, one per line, as ``--indices``) go to
``OUT_DIR/<file stem>.txt``, written to a temporary file and renamed. One summary line per file
is printed; a file that fails is reported and the others go on (the exit status is 1 when any
failed).

Without ``--scheduler`` a ``LocalCluster`` with N worker processes runs on this machine; with
``--scheduler tcp://HOST:8786`` the tasks go to a running cluster (its workers need ``pitsil``
installed and IN_DIR/OUT_DIR at the same paths, e.g. on a shared file system).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np

import pitsil

#: Extensions pitsil reads (``.gz`` is accepted after ply and the text formats).
EXTENSIONS = {"ply", "xyz", "txt", "csv", "asc", "pts", "obj", "off", "ptx", "pcd", "las", "laz", "e57", "bin"}


def is_cloud_file(p: Path) -> bool:
    """A file whose name pitsil recognises as a point cloud."""
    name = p.name.lower()
    if name.endswith(".gz"):
        name = name[:-3]
    return p.is_file() and "." in name and name.rsplit(".", 1)[1] in EXTENSIONS


def stem(p: Path) -> str:
    """The file name without its extension(s): ``scan.ply.gz`` -> ``scan``."""
    name = p.name
    if name.lower().endswith(".gz"):
        name = name[:-3]
    return name.rsplit(".", 1)[0] if "." in name else name


def reduce_file(path: str, seed: int = 0) -> Tuple[np.ndarray, Dict[str, object]]:
    """Selected record indices of one file, as ``pitsil reduce FILE --seed SEED --indices``."""
    cloud = pitsil.read(path)
    ok = np.isfinite(cloud.points).all(axis=1)
    file_index = np.flatnonzero(ok).astype(np.uint32)
    if len(file_index) == 0:
        raise ValueError(f"{path}: no point with finite coordinates")
    pts = cloud.points[ok]
    sensors = [s for s in cloud.scans if s.sensor is not None]
    if cloud.range_data and len(sensors) == len(cloud.scans):
        # Range data: each scan from its own sensor (seed + scan number), results merged.
        selected: List[np.ndarray] = []
        for k, scan in enumerate(cloud.scans):
            # A single scan is the whole file, whatever its record range says.
            lo, hi = (0, len(pts)) if len(cloud.scans) == 1 else np.searchsorted(file_index, [scan.start, scan.stop])
            if hi > lo:
                r = pitsil.reduce(pts[lo:hi], scan.sensor, seed=seed + k, range=True)
                selected.append(file_index[lo:hi][r.selected])
        chosen = np.concatenate(selected) if selected else np.zeros(0, np.uint32)
        how = f"range mode, {len(selected)} sensor(s)"
    elif cloud.range_data:
        raise ValueError(f"{path}: some scans have no sensor position (reduce them with an explicit viewpoint)")
    else:
        vp = pitsil.view_point(cloud.points, up=cloud.up)
        r = pitsil.reduce(pts, vp, seed=seed)
        chosen = file_index[r.selected]
        how = "default view"
    return np.sort(chosen), {"records": len(cloud), "finite": len(file_index), "mode": how}


def process(path: str, out_dir: str, seed: int) -> str:
    """One task: reduce ``path``, write ``out_dir/<stem>.txt``, return the summary line."""
    t0 = time.perf_counter()
    p = Path(path)
    chosen, info = reduce_file(path, seed)
    out = Path(out_dir) / f"{stem(p)}.txt"
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    np.savetxt(tmp, chosen, fmt="%d")
    os.replace(tmp, out)
    secs = time.perf_counter() - t0
    return (
        f"ok    {p.name}: {len(chosen)} of {info['finite']} points kept "
        f"({info['mode']}) -> {out} [{secs:.2f} s]"
    )


def main(argv: List[str]) -> int:
    """Command line: submits one task per file and prints their results as they finish."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("in_dir", type=Path, help="folder of point-cloud files")
    ap.add_argument("out_dir", type=Path, help="folder for <file stem>.txt index files")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786")
    ap.add_argument("--seed", type=int, default=0, help="seed of the per-point draws (default 0)")
    a = ap.parse_args(argv)
    if not a.in_dir.is_dir():
        print(f"dask_batch: {a.in_dir}: not a folder", file=sys.stderr)
        return 2
    if a.workers < 1:
        print("dask_batch: --workers must be at least 1", file=sys.stderr)
        return 2
    files = sorted(p for p in a.in_dir.iterdir() if is_cloud_file(p))
    stems = [stem(p) for p in files]
    if len(set(stems)) != len(stems):
        dup = sorted({s for s in stems if stems.count(s) > 1})
        print(f"dask_batch: files share a stem, their outputs would collide: {dup}", file=sys.stderr)
        return 2
    a.out_dir.mkdir(parents=True, exist_ok=True)

    from dask.distributed import Client, LocalCluster, as_completed

    if a.scheduler:
        client = Client(a.scheduler)
        cluster = None
    else:
        # One thread per worker: the core already runs the levels of a reduction in parallel.
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    failed = 0
    try:
        print(f"dask_batch: {len(files)} files on {client.scheduler.address}", flush=True)
        futures = {
            client.submit(process, str(p.resolve()), str(a.out_dir.resolve()), a.seed, pure=False, key=f"pitsil-{p.name}"): p
            for p in files
        }
        for fut in as_completed(futures):
            p = futures[fut]
            try:
                print(fut.result(), flush=True)
            except Exception as e:  # one bad file must not stop the batch
                failed += 1
                print(f"FAIL  {p.name}: {type(e).__name__}: {e}", flush=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    print(f"dask_batch: {len(files) - failed} done, {failed} failed", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
