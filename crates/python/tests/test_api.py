"""The API: inputs of every kind, outputs, errors, pickling, files."""

import pickle

import numpy as np
import pytest

import pitsil

from conftest import data_file


def sphere(n=2000, seed=1):
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


EYE = (0.0, 0.0, 3.0)


def test_hpr_outputs_ascending_uint32_and_front_half():
    p = sphere()
    v = pitsil.hpr(p, EYE)
    assert v.dtype == np.uint32 and v.ndim == 1
    assert np.all(np.diff(v.astype(np.int64)) > 0)
    # Visible points face the eye; far-side points are hidden.
    assert np.all(p[v, 2] > 0)
    assert 0.2 * len(p) < len(v) < 0.5 * len(p)


def test_every_input_kind_gives_the_same_answer():
    p = sphere(500)
    want = pitsil.hpr(p, EYE, gamma=-1e-3)
    as_list = p.tolist()
    fortran = np.asfortranarray(p)
    f32 = p.astype(np.float32)
    strided = np.repeat(p, 2, axis=1)[:, ::2]  # a non-contiguous view of the same numbers
    for x in (as_list, fortran, strided):
        assert np.array_equal(pitsil.hpr(x, EYE, gamma=-1e-3), want)
    # float32 rounds the coordinates; the answer is that of the rounded points.
    assert np.array_equal(pitsil.hpr(f32, EYE, gamma=-1e-3), pitsil.hpr(f32.astype(np.float64), EYE, gamma=-1e-3))
    ints = (p * 1000).astype(np.int64)
    assert np.array_equal(pitsil.hpr(ints, (0, 0, 3000), gamma=-1e-3), pitsil.hpr(ints.astype(float), (0, 0, 3000), gamma=-1e-3))


def test_radius_and_gamma_are_exclusive_and_checked():
    p = sphere(300)
    with pytest.raises(ValueError, match="not both"):
        pitsil.hpr(p, EYE, gamma=-1e-3, radius=10)
    with pytest.raises(ValueError, match="gamma < 0"):
        pitsil.hpr(p, EYE, gamma=0.5)
    with pytest.raises(ValueError, match="radius"):
        pitsil.hpr(p, EYE, radius=-1)
    with pytest.raises(TypeError):
        pitsil.hpr(p, EYE, gamma="big")
    assert len(pitsil.hpr(p, EYE, radius=1000)) > 0


def test_nan_and_inf_name_the_first_bad_row():
    p = sphere(100)
    p[17, 1] = np.nan
    p[40, 0] = np.inf
    for f in (lambda: pitsil.hpr(p, EYE), lambda: pitsil.reduce(p, EYE), lambda: pitsil.hull(p), lambda: pitsil.tpo(p, EYE, 0.5)):
        with pytest.raises(ValueError, match="row 17"):
            f()


def test_shapes_types_and_empty():
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        pitsil.hpr(np.zeros((10, 2)), EYE)
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        pitsil.hpr(np.zeros(9), EYE)
    with pytest.raises(ValueError, match="empty"):
        pitsil.hpr(np.zeros((0, 3)), EYE)
    with pytest.raises(ValueError):
        pitsil.hpr([[0, 0, 0], [1, 2]], EYE)
    with pytest.raises(TypeError):
        pitsil.hpr([["a", "b", "c"]] * 5, EYE)
    with pytest.raises(TypeError):
        pitsil.hpr(np.array([[1 + 2j, 0, 0]] * 5), EYE)
    with pytest.raises(TypeError):
        pitsil.hpr([[object(), 1, 2]] * 5, EYE)
    with pytest.raises(ValueError, match="viewpoint"):
        pitsil.hpr(sphere(10), (0, 1))
    with pytest.raises(ValueError, match="viewpoint"):
        pitsil.hpr(sphere(10), (0, np.nan, 1))


def test_odd_but_valid_inputs_answer_or_raise_clearly():
    with pytest.raises(ValueError, match="4 distinct points"):
        pitsil.hull([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    with pytest.raises(ValueError, match="coplanar"):
        pitsil.hull([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0.5, 0.2, 0]])
    # Visibility of three (or coplanar) points is well defined: the hull includes the eye.
    tri = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    assert pitsil.hpr(tri, EYE).tolist() == [0, 1, 2]
    r = pitsil.reduce(tri, EYE)
    assert r.visible.tolist() == [True, True, True] and r.pit_level.shape == (3,)
    # Exact duplicates of a vertex are vertices too.
    tet = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 0], [0.1, 0.1, 0.1]]
    assert pitsil.hull(tet).tolist() == [0, 1, 2, 3, 4]
    v, t = pitsil.hull(tet, triangles=True)
    assert t.dtype == np.uint32 and t.shape[1] == 3 and len(t) >= 4
    assert pitsil.tpo(sphere(300), (0, 0, 0), 0.5).dtype == np.uint32


def test_reduce_fields_and_determinism():
    p = sphere(3000)
    r = pitsil.reduce(p, EYE, seed=3)
    assert r.selected.dtype == np.uint32
    assert r.visible.dtype == np.bool_ and r.visible.shape == (3000,)
    assert r.pit_level.dtype == np.uint8 and r.sil_level.dtype == np.uint8
    assert r.gamma_v < 0 and r.gamma_v == pitsil.auto_gamma(p, EYE)
    assert np.all(np.diff(r.selected.astype(np.int64)) > 0)
    assert set(r.selected.tolist()) <= set(np.flatnonzero(r.visible).tolist())
    assert np.array_equal(pitsil.reduce(p, EYE, seed=3).selected, r.selected)
    assert not np.array_equal(pitsil.reduce(p, EYE, seed=4).selected, r.selected)
    fixed = pitsil.reduce(p, EYE, gamma_v=-1e-5)
    assert fixed.gamma_v == -1e-5
    rng = pitsil.reduce(p, EYE, range=True)
    assert rng.visible.all()


def test_reduce_parameters_are_checked():
    p = sphere(300)
    with pytest.raises(ValueError, match="gamma"):
        pitsil.reduce(p, EYE, gamma_v=0.1)
    with pytest.raises(ValueError, match="'auto'"):
        pitsil.reduce(p, EYE, gamma_v="paper")
    with pytest.raises(ValueError, match="one tone per level"):
        pitsil.reduce(p, EYE, pit_e=(0.01, 0.002))
    with pytest.raises(ValueError, match="0 < e <= 1"):
        pitsil.reduce(p, EYE, pit_e=(2, 0.002, 0.001))
    with pytest.raises(ValueError, match="tone"):
        pitsil.reduce(p, EYE, tones=(1, 0.5, 1.5))
    with pytest.raises(ValueError, match="seed"):
        pitsil.reduce(p, EYE, seed=-1)
    with pytest.raises(TypeError, match="seed"):
        pitsil.reduce(p, EYE, seed=1.5)
    with pytest.raises(TypeError):
        pitsil.reduce(p, EYE, pit_e="0.01")
    # Fewer levels, with their tones, are fine.
    r = pitsil.reduce(p, EYE, pit_e=[0.01], tones=[1], sil_e=[], sil_tones=[])
    assert r.sil_level.max() == 0 and len(r.pit_counts) == 1


def test_results_and_options_pickle():
    p = sphere(500)
    opts = dict(gamma_v=-1e-4, pit_e=(0.01, 0.002), tones=(1, 0.5), seed=9)
    opts2 = pickle.loads(pickle.dumps(opts))
    r = pitsil.reduce(p, EYE, **opts2)
    r2 = pickle.loads(pickle.dumps(r))
    assert isinstance(r2, pitsil.Reduction)
    for k in ("selected", "visible", "pit_level", "sil_level"):
        assert np.array_equal(getattr(r, k), getattr(r2, k))
    assert r2.gamma_v == r.gamma_v and r2.pit_counts == r.pit_counts
    c = pitsil.read(data_file("libe57_pumpAVisualReferenceImage.e57"))
    c2 = pickle.loads(pickle.dumps(c))
    assert np.array_equal(c.points, c2.points, equal_nan=True)
    assert c2.scans == c.scans and c2.attributes.keys() == c.attributes.keys()


def test_read_keeps_invalid_rows_as_nan_and_gives_scans():
    c = pitsil.read(data_file("pcl_table_scene_mug_stereo_textured.pcd"))
    assert c.points.shape == (640 * 480, 3) and c.points.dtype == np.float64
    bad = ~np.isfinite(c.points).all(axis=1)
    assert 0 < bad.sum() < len(c)
    assert c.grid == (480, 640) or c.grid == (640, 480)
    e = pitsil.read(data_file("libe57_pumpAVisualReferenceImage.e57"))
    assert len(e.scans) == 1 and e.scans[0].sensor == (0.0, 0.0, 0.0)
    assert e.scans[0].start == 0 and e.scans[0].stop == len(e)
    assert {"red", "green", "blue"} <= set(e.attributes)
    assert all(v.shape == (len(e),) for v in e.attributes.values())


def test_read_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        pitsil.read(tmp_path / "missing.ply")
    with pytest.raises(IsADirectoryError):
        pitsil.read(tmp_path)
    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n")
    with pytest.raises(ValueError, match="bad.ply"):
        pitsil.read(bad)
    unknown = tmp_path / "x.doc"
    unknown.write_text("1 2 3\n")
    with pytest.raises(ValueError, match="unknown point-cloud format"):
        pitsil.read(unknown)


@pytest.mark.parametrize("ext", ["ply", "xyz", "csv", "laz"])
def test_write_then_read_round_trips(tmp_path, ext):
    p = sphere(200) * 10
    attrs = {"intensity": np.linspace(0, 1, 200), "red": np.arange(200) % 256}
    out = tmp_path / f"out.{ext}"
    pitsil.write(out, p, attrs)
    c = pitsil.read(out)
    tol = 1e-5 if ext == "laz" else 1e-12
    assert np.allclose(c.points, p, atol=tol, rtol=0)
    if ext in ("ply", "csv"):
        assert np.allclose(c.attributes["intensity"], attrs["intensity"])
        assert np.array_equal(c.attributes["red"], attrs["red"].astype(float))


def test_write_errors(tmp_path):
    p = sphere(10)
    with pytest.raises(ValueError, match="unknown output format"):
        pitsil.write(tmp_path / "a.doc", p)
    with pytest.raises(ValueError, match="cannot write"):
        pitsil.write(tmp_path / "a.e57", p)
    with pytest.raises(ValueError, match="shape"):
        pitsil.write(tmp_path / "a.ply", p, {"i": np.zeros(3)})
    with pytest.raises(ValueError, match="x/y/z"):
        pitsil.write(tmp_path / "a.ply", p, {"x": np.zeros(10)})
    with pytest.raises(TypeError):
        pitsil.write(tmp_path / "a.ply", p, {"i": np.array(["a"] * 10)})
    with pytest.raises(FileNotFoundError):
        pitsil.write(tmp_path / "no" / "such" / "dir" / "a.ply", p)
    assert not (tmp_path / "a.ply").exists()


def test_view_point_is_the_cli_default_view():
    p = np.array([[0, 0, 0], [1, 1, 1], [np.nan, 0, 0]], dtype=float)
    vp = pitsil.view_point(p)
    assert vp[0] == 0.5 and vp[1] == 0.5 and abs(vp[2] - (0.5 + 1.5 * 3**0.5)) < 1e-12
    side = pitsil.view_point(p, 90, 0, 1)
    assert abs(side[0] - (0.5 + 3**0.5)) < 1e-12
    with pytest.raises(ValueError):
        pitsil.view_point(p, 0, 0, 0)


def test_docstrings_everywhere():
    for name in pitsil.__all__:
        obj = getattr(pitsil, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 40, name


def test_type_stubs_cover_the_native_module():
    import re
    from pathlib import Path

    from pitsil import _pitsil

    stub = (Path(pitsil.__file__).parent / "_pitsil.pyi").read_text()
    declared = set(re.findall(r"^(?:def|class) (\w+)", stub, re.M)) | set(re.findall(r"^(\w+): ", stub, re.M))
    native = {n for n in dir(_pitsil) if not n.startswith("_")}
    assert native == declared, (native ^ declared)
    for cls in (_pitsil.Reducer, _pitsil.CancelToken):
        body = stub.split(f"class {cls.__name__}:")[1].split("\nclass ")[0].split("\ndef ")[0]
        methods = set(re.findall(r"^    def (\w+)", body, re.M)) - {"__init__", "__len__"}
        assert methods == {n for n in dir(cls) if not n.startswith("_")}, cls
