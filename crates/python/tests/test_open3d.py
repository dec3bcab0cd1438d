"""pitsil.hpr(points, cam, radius=R) returns every index Open3D's hidden_point_removal returns."""

import numpy as np
import pytest

import pitsil

from conftest import IN_CI, data_file

try:
    import open3d as o3d
except ImportError:  # pragma: no cover - depends on the environment
    o3d = None


def need_open3d():
    if o3d is None:
        msg = "skipped: open3d is not installed (pip install open3d-cpu; Debian needs libusb-1.0-0)"
        if IN_CI:
            pytest.fail(msg)
        pytest.skip(msg)


@pytest.mark.parametrize(
    "name,view,diagonals",
    [
        ("stanford_bun_zipper.ply", (0, 0), 100),
        ("cyberware_horse.ply", (90, 10), 100),
        ("stanford_dragon_vrip_res2.ply.gz", (0, 0), 100),
        ("stanford_dragon_vrip_res2.ply.gz", (30, 20), 1000),
    ],
)
def test_pitsil_finds_every_point_open3d_finds(name, view, diagonals):
    need_open3d()
    pts = pitsil.read(data_file(name)).points
    cam = pitsil.view_point(pts, *view)
    diag = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    radius = diagonals * diag
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    _, theirs = pcd.hidden_point_removal(list(cam), radius)
    theirs = np.unique(np.asarray(theirs, dtype=np.int64))
    ours = pitsil.hpr(pts, cam, radius=radius)
    missing = np.setdiff1d(theirs, ours)
    extra = np.setdiff1d(ours, theirs)
    print(f"{name} R={diagonals} diagonals: open3d {len(theirs)}, pitsil {len(ours)} (+{len(extra)})")
    assert len(missing) == 0, f"pitsil misses {len(missing)} points Open3D returns: {missing[:10]}"
    # The extra points are hull vertices qhull dropped (pitsil's hull is exact and validated
    # by the core's tests): a handful, never a different answer.
    assert len(extra) <= 0.01 * len(theirs) + 10
