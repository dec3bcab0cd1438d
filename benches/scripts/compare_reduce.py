#!/usr/bin/env python3
"""The paper's default cascade (7 hulls) with pitsil vs the same cascade in numpy + scipy (qhull).

Usage: python3 benches/scripts/compare_reduce.py [--pitsil target/release/pitsil] [--repeat 3]
       [--model ../shared/data/extra/stanford_dragon_vrip.ply.gz] [--other OTHER_PITSIL] [--idle S]

The model is converted once to a binary little-endian PLY (float64 x,y,z) so that parsers are not
what is timed. Both sides use the paper's parameters: gamma_v = -1e-5, pit e = (0.01, 0.002, 0.001), the same
three values for the silhouettes (TPO gamma = -gamma_v / s), tones (1, 0.5, 0.25). pitsil is timed as a whole process
(`pitsil reduce ... --indices`; one untimed run writes `--labels` for the agreement check), with the default thread pool and with RAYON_NUM_THREADS=1; the
reference is timed twice: as a whole process like pitsil's (`compare_reduce.py --reference-run
PLY VIEWPOINT OUT`: start-up, imports, reading the binary PLY with numpy, the seven hulls, writing
its three label arrays with np.save; checked equal to the in-process labels) and in-process (the
hulls and set logic alone). Each round starts with one untimed pitsil run (a warm-up: the
first process after several idle seconds pays more for fresh memory); `--idle S` instead waits S
seconds before each timed pitsil run (9 or more: every run pays that). The pitsil runs of a round
take turns at going first. It prints medians, the ratios, and how
well the two label sets agree (qhull is not exact, so a few near-degenerate points may differ).
`--other` times a second pitsil binary (e.g. an older build) in the same interleaved runs, on 2
threads, and checks that its `--indices` output is byte for byte the same. Each ratio printed is
the median over the rounds of (reference time / pitsil time) of the same round.
"""
import argparse, gzip, os, shutil, statistics, subprocess, sys, tempfile, time
import numpy as np
from scipy.spatial import ConvexHull

GAMMA_V = -1e-5
PIT_E = (0.01, 0.002, 0.001)
SIL_E = PIT_E
TONES = (1.0, 0.5, 0.25)


def read_ascii_ply(path):
    op = gzip.open if path.endswith(".gz") else open
    with op(path, "rb") as f:
        n = None
        props = []
        while True:
            line = f.readline().decode("ascii", "replace").strip()
            if line.startswith("element vertex"):
                n = int(line.split()[2])
            elif line.startswith("property") and n is not None and len(props) >= 0 and "list" not in line:
                props.append(line.split()[-1])
            elif line.startswith("element") and n is not None:
                props.append(None)
            if line == "end_header":
                break
        data = np.loadtxt(f, max_rows=n, usecols=(0, 1, 2))
    return data


def write_ply(path, pts):
    with open(path, "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(pts))
        f.write(b"property double x\nproperty double y\nproperty double z\nend_header\n")
        f.write(np.ascontiguousarray(pts, dtype="<f8").tobytes())


def hull_set(pts, c, gamma):
    d = pts - c
    r = np.linalg.norm(d, axis=1, keepdims=True)
    img = d * r ** (gamma - 1.0)
    img = np.vstack([img, np.zeros((1, 3))])
    v = ConvexHull(img).vertices
    return v[v < len(pts)]


def reference(pts, c):
    n = len(pts)
    vis = np.zeros(n, bool)
    vis[hull_set(pts, c, GAMMA_V)] = True
    vi = np.flatnonzero(vis)
    pit = np.zeros(n, np.uint8)
    sil = np.zeros(n, np.uint8)
    for j, e in enumerate(PIT_E):
        keep = np.zeros(n, bool)
        keep[hull_set(pts, c, GAMMA_V / e)] = True
        m = vis & ~keep & (pit == 0)
        pit[m] = j + 1
    vp = pts[vi]
    for j, s in enumerate(SIL_E):
        keep = np.zeros(n, bool)
        keep[vi[hull_set(vp, c, -GAMMA_V / s)]] = True
        m = vis & ~keep & (sil == 0)
        sil[m] = j + 1
    return vis, pit, sil


def read_binary_ply(path):
    """The float64 x,y,z PLY that write_ply writes."""
    with open(path, "rb") as f:
        n = None
        while True:
            line = f.readline().strip()
            if line.startswith(b"element vertex"):
                n = int(line.split()[2])
            if line == b"end_header":
                break
        return np.fromfile(f, dtype="<f8", count=3 * n).reshape(n, 3)


def reference_run(ply, vp, out):
    """The reference as a process of its own: read, the seven hulls, write the labels."""
    pts = read_binary_ply(ply)
    c = np.array([float(x) for x in vp.split(",")])
    vis, pit, sil = reference(pts, c)
    np.save(out, np.stack([vis.astype(np.uint8), pit, sil]))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    if len(sys.argv) == 5 and sys.argv[1] == "--reference-run":
        reference_run(*sys.argv[2:])
        return
    ap = argparse.ArgumentParser()
    ap.add_argument("--pitsil", default=os.path.join(here, "../../target/release/pitsil"))
    ap.add_argument("--model", default=os.path.join(here, "../../../shared/data/extra/stanford_dragon_vrip.ply.gz"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--other", help="a second pitsil binary to time and compare")
    ap.add_argument("--idle", type=float, default=0.0,
                    help="seconds to wait before each pitsil run (9 or more: every run touches memory the host has taken back)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="pitsil-reduce-")
    pts = read_ascii_ply(a.model)
    ply = os.path.join(tmp, "model.ply")
    write_ply(ply, pts)
    lo, hi = pts.min(0), pts.max(0)
    c = (lo + hi) / 2 + np.array([0.0, 0.0, 1.5 * np.linalg.norm(hi - lo)])
    vp = ",".join(repr(float(x)) for x in c)
    cmd = [a.pitsil, "reduce", ply, "--viewpoint", vp, "--gamma-v", str(GAMMA_V),
           "--pit-e", ",".join(map(str, PIT_E)), "--tones", ",".join(map(str, TONES)),
           "--sil-e", ",".join(map(str, SIL_E)), "--sil-tones", ",".join(map(str, TONES)),
           "--seed", "1", "--indices", os.path.join(tmp, "sel.txt"), "-q"]
    # The timed runs write the selected indices; one more run writes the labels for the check.
    p = subprocess.run(cmd + ["--labels", os.path.join(tmp, "labels.csv")], capture_output=True, text=True)
    if p.returncode:
        sys.exit(p.stderr)
    runs = [("2 threads", a.pitsil, {}), ("1 thread", a.pitsil, {"RAYON_NUM_THREADS": "1"})]
    if a.other:
        runs.append(("other, 2 threads", a.other, {}))
    times = {key: [] for key, _, _ in runs}
    ref, ref_process = [], []
    # Interleaved, so that both sides see the same load. The first process after several idle
    # seconds pays more for its fresh memory (the VM hands idle memory back to its host, see
    # BENCHMARKS.md): one untimed run after the reference puts every timed run in the state of
    # the one before it, as a benchmark tool's warm-up does; `--idle` measures the other state.
    for r in range(a.repeat):
        if a.idle == 0:
            subprocess.run(cmd, capture_output=True)
        for key, binary, env in runs[r % len(runs):] + runs[:r % len(runs)]:
            time.sleep(a.idle)
            out = os.path.join(tmp, "sel-other.txt" if binary != a.pitsil else "sel.txt")
            run = [binary] + cmd[1:-2] + [out, "-q"]
            t = time.perf_counter()
            p = subprocess.run(run, env={**os.environ, **env}, capture_output=True, text=True)
            times[key].append(time.perf_counter() - t)
            if p.returncode:
                sys.exit(p.stderr)
        t = time.perf_counter()
        vis, pit, sil = reference(pts, c)
        ref.append(time.perf_counter() - t)
        ref_out = os.path.join(tmp, "reference.npy")
        t = time.perf_counter()
        p = subprocess.run([sys.executable, os.path.abspath(__file__), "--reference-run", ply, vp, ref_out],
                           capture_output=True, text=True)
        ref_process.append(time.perf_counter() - t)
        if p.returncode:
            sys.exit(p.stderr)
        if not np.array_equal(np.load(ref_out), np.stack([vis.astype(np.uint8), pit, sil])):
            sys.exit("the reference process gave other labels than the in-process reference")
    lab = np.loadtxt(os.path.join(tmp, "labels.csv"), delimiter=",", skiprows=1, dtype=np.int64)
    agree_v = np.mean(lab[:, 1].astype(bool) == vis)
    agree_p = np.mean(lab[:, 2] == pit)
    agree_s = np.mean(lab[:, 3] == sil)
    if a.other:
        with open(os.path.join(tmp, "sel.txt"), "rb") as f1, open(os.path.join(tmp, "sel-other.txt"), "rb") as f2:
            same = f1.read() == f2.read()
    m2, m1, mr = (statistics.median(times["2 threads"]), statistics.median(times["1 thread"]), statistics.median(ref))
    ratio = {key: statistics.median(r / t for r, t in zip(ref, times[key])) for key in times}
    ratio_p = {key: statistics.median(r / t for r, t in zip(ref_process, times[key])) for key in times}
    mp = statistics.median(ref_process)
    print(f"model: {os.path.basename(a.model)} ({len(pts):,} points), viewpoint {vp}")
    print("| run | median wall | vs the reference process | vs the in-process reference |")
    print("|---|---|---|---|")
    print(f"| numpy + scipy.spatial.ConvexHull, 7 hulls, whole process | {mp:.3f} s | 1.0x | |")
    print(f"| numpy + scipy.spatial.ConvexHull, 7 hulls, in-process | {mr:.3f} s | | 1.0x |")
    print(f"| pitsil reduce, whole process, 2 threads | {m2:.3f} s | {ratio_p['2 threads']:.1f}x | {ratio['2 threads']:.1f}x |")
    print(f"| pitsil reduce, whole process, RAYON_NUM_THREADS=1 | {m1:.3f} s | {ratio_p['1 thread']:.1f}x | {ratio['1 thread']:.1f}x |")
    if a.other:
        mo = statistics.median(times["other, 2 threads"])
        print(f"| {a.other}, whole process, 2 threads | {mo:.3f} s | {ratio_p['other, 2 threads']:.1f}x | {ratio['other, 2 threads']:.1f}x |")
        print(f"--indices of {a.other}: {'identical' if same else 'DIFFERENT'}")
    print(f"parallel speed-up of the levels (1 thread / 2 threads): {m1 / m2:.2f}x")
    print(f"label agreement with the qhull reference: visible {agree_v:.5f}, pit_level {agree_p:.5f}, sil_level {agree_s:.5f}")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
