"""The GIL is released while the core works: Python threads run reductions in parallel."""

import threading
import time

import numpy as np

import pitsil

from conftest import data_file


def load():
    pts = pitsil.read(data_file("stanford_dragon_vrip_res2.ply.gz")).points
    return pts, pitsil.view_point(pts)


def test_python_runs_while_a_reduction_works():
    pts, vp = load()
    done = threading.Event()
    result = {}

    def work():
        result["r"] = pitsil.reduce(pts, vp)
        done.set()

    t = threading.Thread(target=work)
    ticks = 0
    t.start()
    start = time.perf_counter()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    elapsed = time.perf_counter() - start
    t.join()
    # With the GIL held this loop could not tick until the reduction ended.
    assert elapsed > 0.05
    assert ticks > 10, (ticks, elapsed)
    assert len(result["r"]) > 0


def test_two_threads_reduce_in_parallel_with_the_same_results():
    pts, vp = load()
    one = pitsil.reduce(pts, vp, seed=1)
    intervals = [None, None]
    results = [None, None]
    barrier = threading.Barrier(2)

    def work(k):
        barrier.wait()
        t0 = time.perf_counter()
        results[k] = pitsil.reduce(pts, vp, seed=1)
        intervals[k] = (t0, time.perf_counter())

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = intervals
    overlap = min(a1, b1) - max(a0, b0)
    shorter = min(a1 - a0, b1 - b0)
    print(f"two reductions: {a1 - a0:.3f} s and {b1 - b0:.3f} s, overlapping {overlap:.3f} s")
    # Serialized by a held GIL they would not overlap at all.
    assert overlap > 0.5 * shorter
    for r in results:
        assert np.array_equal(r.selected, one.selected)
        assert np.array_equal(r.pit_level, one.pit_level)
