"""Shared helpers of the pitsil Python tests: the real data in ../shared/data and the CLI binary."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
DATA = Path(os.environ.get("PITSIL_DATA", ROOT.parent / "shared" / "data"))
IN_CI = os.environ.get("CI") == "true"


def data_file(name: str) -> Path:
    """Path of a shared data file; skips the test when it is missing (fails under CI=true)."""
    p = DATA / name
    if not p.exists():
        msg = f"skipped: shared data missing at {p}"
        if IN_CI:
            pytest.fail(msg)
        pytest.skip(msg)
    return p


def cli() -> str:
    """The `pitsil` binary (PITSIL_CLI, target/release/pitsil or PATH); skips when absent (fails under CI)."""
    for c in (os.environ.get("PITSIL_CLI"), str(ROOT / "target" / "release" / "pitsil"), shutil.which("pitsil")):
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    msg = "skipped: no pitsil binary (cargo build --release -p pitsil, or set PITSIL_CLI)"
    if IN_CI:
        pytest.fail(msg)
    pytest.skip(msg)


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """Runs the CLI quietly; fails the test with its stderr when it fails."""
    r = subprocess.run([cli(), *args, "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def read_indices(path: Path) -> np.ndarray:
    """An --indices file as a uint32 array."""
    text = Path(path).read_text().split()
    return np.array([int(t) for t in text], dtype=np.uint32)


def read_labels(path: Path) -> dict:
    """A --labels CSV as arrays per column."""
    a = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.int64, ndmin=2)
    return {"visible": a[:, 1], "pit_level": a[:, 2], "sil_level": a[:, 3], "selected": a[:, 4]}
