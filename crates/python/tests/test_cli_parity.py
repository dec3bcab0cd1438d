"""pitsil.reduce / hpr / hull give exactly what the CLI writes for the same points, viewpoint and seed."""

import numpy as np
import pytest

import pitsil

from conftest import data_file, read_indices, read_labels, run_cli


def finite(cloud):
    """Finite rows of a cloud and their file indices (what the CLI reduces)."""
    ok = np.isfinite(cloud.points).all(axis=1)
    return cloud.points[ok], np.flatnonzero(ok).astype(np.uint32)


@pytest.mark.parametrize(
    "name,viewpoint,seed",
    [
        ("stanford_bun_zipper.ply", None, 0),
        ("stanford_bun_zipper.ply", (-0.1, 0.2, 0.5), 7),
        ("cyberware_horse.ply", None, 0),
    ],
)
def test_reduce_matches_cli_indices_and_labels(tmp_path, name, viewpoint, seed):
    path = data_file(name)
    cloud = pitsil.read(path)
    pts, _ = finite(cloud)
    args = ["reduce", str(path), "--indices", str(tmp_path / "i.txt"), "--labels", str(tmp_path / "l.csv"), "--seed", str(seed)]
    if viewpoint is None:
        viewpoint = pitsil.view_point(cloud.points)  # the CLI's default view
    else:
        args += ["--viewpoint", ",".join(repr(c) for c in viewpoint)]
    run_cli(*args)
    r = pitsil.reduce(pts, viewpoint, seed=seed)
    assert np.array_equal(r.selected, read_indices(tmp_path / "i.txt"))
    labels = read_labels(tmp_path / "l.csv")
    assert np.array_equal(r.visible.astype(np.int64), labels["visible"])
    assert np.array_equal(r.pit_level.astype(np.int64), labels["pit_level"])
    assert np.array_equal(r.sil_level.astype(np.int64), labels["sil_level"])
    assert r.pit_level.max() >= 2 and r.sil_level.max() >= 2  # the levels are exercised


def test_range_scan_with_invalid_records_matches_cli(tmp_path):
    # Organized PCD with NaN pixels and a sensor: the CLI reduces its finite points in range
    # mode from the sensor, draws indexed by position among the finite points.
    path = data_file("pcl_table_scene_mug_stereo_textured.pcd")
    cloud = pitsil.read(path)
    assert len(cloud.scans) == 1 and cloud.scans[0].sensor is not None
    pts, file_idx = finite(cloud)
    run_cli("reduce", str(path), "--indices", str(tmp_path / "i.txt"), "--seed", "5")
    r = pitsil.reduce(pts, cloud.scans[0].sensor, seed=5, range=True)
    assert np.array_equal(file_idx[r.selected], read_indices(tmp_path / "i.txt"))


def test_paper_preset_and_custom_levels_match_cli(tmp_path):
    path = data_file("stanford_bun_zipper.ply")
    pts = pitsil.read(path).points
    vp = (0.05, 0.3, 0.4)
    run_cli(
        "reduce", str(path), "--viewpoint", "0.05,0.3,0.4", "--gamma-v", "-1e-5",
        "--pit-e", "0.01,0.005", "--tones", "1,0.3", "--sil-e", "1", "--sil-tones", "0.7",
        "--indices", str(tmp_path / "i.txt"),
    )
    r = pitsil.reduce(pts, vp, gamma_v=-1e-5, pit_e=(0.01, 0.005), tones=(1, 0.3), sil_e=(1,), sil_tones=(0.7,))
    assert np.array_equal(r.selected, read_indices(tmp_path / "i.txt"))


def test_hpr_and_hull_match_cli(tmp_path):
    path = data_file("cyberware_horse.ply")
    pts = pitsil.read(path).points
    vp = pitsil.view_point(pts, 90, 10)
    vps = ",".join(repr(c) for c in vp)
    run_cli("visible", str(path), "--viewpoint", vps, "--indices", str(tmp_path / "a.txt"))
    assert np.array_equal(pitsil.hpr(pts, vp), read_indices(tmp_path / "a.txt"))
    run_cli("visible", str(path), "--viewpoint", vps, "--radius", "50", "--indices", str(tmp_path / "b.txt"))
    assert np.array_equal(pitsil.hpr(pts, vp, radius=50), read_indices(tmp_path / "b.txt"))
    run_cli("hull", str(path), "--indices", str(tmp_path / "h.txt"))
    assert np.array_equal(pitsil.hull(pts), read_indices(tmp_path / "h.txt"))
    run_cli("occluding", str(path), "--target", "0,0,0", "--gamma", "0.5", "--indices", str(tmp_path / "t.txt"))
    assert np.array_equal(pitsil.tpo(pts, (0, 0, 0), 0.5), read_indices(tmp_path / "t.txt"))
