"""Previews and the Reducer: the same results as reduce / preview / the CLI, checked arguments."""

import threading
import time

import numpy as np
import pytest

import pitsil

from conftest import data_file, read_indices, run_cli


def bumpy(n, seed=0):
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return v * (1 + 0.05 * np.sin(7 * v[:, :1]) * np.cos(5 * v[:, 1:2]))


def orbit(k, r=4.0):
    a = np.radians(2.0 * k)
    return (r * np.sin(a), 0.5, r * np.cos(a))


def test_preview_fields_subsample_and_determinism():
    p = bumpy(20_000)
    pv = pitsil.preview(p, orbit(0), factor=16, seed=3)
    assert pv.subsample.dtype == np.uint32 and pv.selected.dtype == np.uint32
    assert len(pv.subsample) == 1250
    assert np.all(np.diff(pv.subsample.astype(np.int64)) > 0)
    assert np.isin(pv.selected, pv.subsample).all()
    assert pv.reduction.visible.shape == (1250,)
    # The selection is the subsample's reduction mapped to the cloud's indices.
    assert np.array_equal(pv.subsample[pv.reduction.selected], pv.selected)
    # The subsample does not depend on the view; it does on the seed.
    assert np.array_equal(pitsil.preview(p, orbit(5), seed=3).subsample, pv.subsample)
    assert not np.array_equal(pitsil.preview(p, orbit(0), seed=4).subsample, pv.subsample)
    # factor=1 is the full reduction.
    whole = pitsil.preview(p, orbit(0), factor=1, seed=3)
    assert np.array_equal(whole.selected, pitsil.reduce(p, orbit(0), seed=3).selected)
    assert 0 < pv.kept_fraction() < 1 and len(pv) == len(pv.selected)


def test_preview_matches_cli(tmp_path):
    path = data_file("stanford_bun_zipper.ply")
    pts = pitsil.read(path).points
    vp = (0.05, 0.3, 0.4)
    run_cli("reduce", str(path), "--viewpoint", ",".join(map(repr, vp)), "--preview", "16", "--seed", "7",
            "--indices", str(tmp_path / "i.txt"))
    assert np.array_equal(pitsil.preview(pts, vp, factor=16, seed=7).selected, read_indices(tmp_path / "i.txt"))


def test_reducer_gives_reduce_and_preview_from_every_view():
    p = bumpy(20_000, seed=2)
    p = np.concatenate([p, p[100:400]])  # exact duplicates
    reducer = pitsil.Reducer(p)
    assert len(reducer) == len(p) and "20300" in repr(reducer)
    for k, (seed, factor) in enumerate([(1, 16), (1, 16), (2, 16), (2, 4), (2, 16)]):
        c = orbit(k)
        pv = reducer.preview(c, factor=factor, seed=seed)
        ref = pitsil.preview(p, c, factor=factor, seed=seed)
        assert np.array_equal(pv.selected, ref.selected) and np.array_equal(pv.subsample, ref.subsample)
        assert pv.reduction.gamma_v == ref.reduction.gamma_v
        r = reducer.reduce(c, seed=seed)
        full = pitsil.reduce(p, c, seed=seed)
        for name in ("selected", "visible", "pit_level", "sil_level"):
            assert np.array_equal(getattr(r, name), getattr(full, name)), name
        assert r.gamma_v == full.gamma_v
    fixed = reducer.reduce(orbit(0), gamma_v=-1e-5, pit_e=[0.01], tones=[1], sil_e=[], sil_tones=[])
    assert fixed.gamma_v == -1e-5 and len(fixed.pit_counts) == 1
    assert reducer.reduce(orbit(0), range=True).visible.all()


def test_reducer_pickles_as_its_points():
    import pickle

    p = bumpy(3000)
    reducer = pitsil.Reducer(p)
    reducer.reduce(orbit(0))
    again = pickle.loads(pickle.dumps(reducer))
    assert isinstance(again, pitsil.Reducer) and len(again) == 3000
    assert np.array_equal(again.reduce(orbit(1)).selected, pitsil.reduce(p, orbit(1)).selected)
    pv = reducer.preview(orbit(1), factor=4)
    pv2 = pickle.loads(pickle.dumps(pv))
    assert isinstance(pv2, pitsil.Preview) and np.array_equal(pv2.selected, pv.selected)
    assert np.array_equal(pv2.reduction.pit_level, pv.reduction.pit_level)


def test_reducer_and_preview_errors():
    p = bumpy(2000)
    with pytest.raises(ValueError, match="factor"):
        pitsil.preview(p, orbit(0), factor=0)
    with pytest.raises(TypeError, match="factor"):
        pitsil.preview(p, orbit(0), factor=2.5)
    bad = p.copy()
    bad[17, 1] = np.nan
    with pytest.raises(ValueError, match="17"):
        pitsil.Reducer(bad)
    reducer = pitsil.Reducer(p)
    with pytest.raises(ValueError, match="viewpoint"):
        reducer.reduce((0, np.inf, 1))
    with pytest.raises(ValueError, match="gamma"):
        reducer.reduce(orbit(0), gamma_v=0.5)
    with pytest.raises(ValueError, match="one tone per level"):
        reducer.preview(orbit(0), pit_e=(0.01, 0.002))
    with pytest.raises(ValueError, match="factor"):
        reducer.preview(orbit(0), factor=-3)
    # Too few points for a hull: the same answer as reduce.
    assert np.array_equal(pitsil.Reducer(p[:3]).reduce(orbit(0)).selected, pitsil.reduce(p[:3], orbit(0)).selected)
    # The reducer still works after errors.
    assert np.array_equal(reducer.reduce(orbit(0)).selected, pitsil.reduce(p, orbit(0)).selected)


def test_one_reducer_in_two_threads_answers_or_raises():
    p = bumpy(60_000)
    reducer = pitsil.Reducer(p)
    expected = pitsil.reduce(p, orbit(0)).selected
    outcomes = []
    barrier = threading.Barrier(2)

    def work():
        barrier.wait()
        try:
            outcomes.append(np.array_equal(reducer.reduce(orbit(0)).selected, expected))
        except RuntimeError as e:
            outcomes.append(str(e))

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    # Each call either gives the right answer or a RuntimeError; at least one answers.
    assert True in outcomes, outcomes
    assert all(o is True or "borrow" in o.lower() for o in outcomes), outcomes


def test_a_cancelled_token_stops_reductions_and_previews_promptly():
    p = bumpy(400_000, seed=3)
    reducer = pitsil.Reducer(p)
    full = reducer.reduce(orbit(0))  # the reducer's memory is warm; its result is the reference
    token = pitsil.CancelToken()
    assert not token.cancelled and "False" in repr(token)
    outcome = {}

    def work():
        t0 = time.perf_counter()
        try:
            reducer.reduce(orbit(1), cancel=token)
            outcome["result"] = "finished"
        except pitsil.Cancelled as e:
            outcome["result"] = str(e)
        outcome["seconds"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    uncancelled = pitsil.reduce(p, orbit(1))
    whole = time.perf_counter() - t0
    thread = threading.Thread(target=work)
    thread.start()
    time.sleep(0.02)
    token.cancel()
    thread.join()
    assert token.cancelled
    assert outcome["result"] != "finished", outcome
    assert "cancel" in outcome["result"].lower(), outcome
    assert outcome["seconds"] < 0.8 * whole, (outcome, whole)
    # Every entry point raises on a cancelled token, and the reducer still works after it.
    for call in (
        lambda: pitsil.reduce(p[:5000], orbit(0), cancel=token),
        lambda: pitsil.preview(p[:5000], orbit(0), cancel=token),
        lambda: reducer.preview(orbit(0), cancel=token),
    ):
        with pytest.raises(pitsil.Cancelled):
            call()
    assert np.array_equal(reducer.reduce(orbit(1)).selected, uncancelled.selected)
    # An uncancelled token changes nothing.
    assert np.array_equal(reducer.reduce(orbit(0), cancel=pitsil.CancelToken()).selected, full.selected)
    with pytest.raises(TypeError, match="CancelToken"):
        pitsil.reduce(p[:5000], orbit(0), cancel=True)
