"""The README's example runs, and examples/dask_batch.py runs on a real LocalCluster."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from conftest import data_file, read_indices, run_cli

HERE = Path(__file__).resolve().parents[1]


def test_readme_example_runs_and_draws(tmp_path):
    data_file("stanford_bun_zipper.ply")
    text = (HERE / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "README.md has no python example"
    code = blocks[0]
    env = dict(os.environ, MPLBACKEND="Agg")
    # The example reads ../shared/data relative to the repository root and writes reduced.png.
    r = subprocess.run([sys.executable, "-c", code], cwd=HERE.parents[1], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    png = HERE.parents[1] / "reduced.png"
    assert png.exists() and png.stat().st_size > 10_000
    shutil.move(str(png), tmp_path / "reduced.png")


def test_dask_batch_on_a_local_cluster(tmp_path):
    bunny = data_file("stanford_bun_zipper.ply")
    pcd = data_file("pcl_table_scene_mug_stereo_textured.pcd")
    src, out = tmp_path / "in", tmp_path / "out"
    src.mkdir()
    shutil.copy(bunny, src / "bunny.ply")
    shutil.copy(pcd, src / "table.pcd")
    (src / "broken.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n1\n")
    (src / "notes.md").write_text("not a cloud\n")
    r = subprocess.run(
        [sys.executable, str(HERE / "examples" / "dask_batch.py"), str(src), str(out), "--workers", "2"],
        capture_output=True, text=True, timeout=900,
    )
    print(r.stdout, r.stderr)
    assert r.returncode == 1, "one file failed, so the exit status is 1"
    lines = [l for l in r.stdout.splitlines() if l.startswith(("ok", "FAIL"))]
    assert len(lines) == 3
    assert any(l.startswith("FAIL  broken.ply") for l in lines)
    assert any(l.startswith("ok    bunny.ply") and "default view" in l for l in lines)
    assert any(l.startswith("ok    table.pcd") and "range mode" in l for l in lines)
    assert sorted(p.name for p in out.iterdir()) == ["bunny.txt", "table.txt"]
    for name, f in (("bunny", bunny), ("table", pcd)):
        run_cli("reduce", str(f), "--indices", str(tmp_path / f"{name}-cli.txt"))
        ours = read_indices(out / f"{name}.txt")
        assert len(ours) > 100
        assert np.array_equal(ours, read_indices(tmp_path / f"{name}-cli.txt")), name
