//! Integration tests of the `pitsil` binary: the flags scripts rely on, hull indices against an
//! exact reference, error handling (exit code 2, no output, no panic), interruption, a golden
//! image of the reduced bunny, and the help texts.
//!
//! Run with `cargo test -p pitsil --test cli`. Tests that need the shared data
//! (`../shared/data` beside the repository, or `$PITSIL_DATA`) print `skipped: ...` and pass
//! when it is missing, and fail under `CI=true`.
//! Regenerate the golden image with `PITSIL_BLESS=1 cargo test -p pitsil --test cli golden`.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use pitsil_core::validate::{check_hull, is_extreme_brute_force};
use pitsil_core::DVec3;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// The result of one run of the binary.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn to_run(o: Output) -> Run {
    Run {
        code: o.status.code(),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

fn cmd() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pitsil"))
}

fn pitsil<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Run {
    to_run(cmd().args(args).output().expect("cannot start pitsil"))
}

fn pitsil_env<S: AsRef<std::ffi::OsStr>>(args: &[S], key: &str, value: &str) -> Run {
    to_run(
        cmd()
            .args(args)
            .env(key, value)
            .output()
            .expect("cannot start pitsil"),
    )
}

fn describe(r: &Run) -> String {
    format!(
        "exit {:?}\n--- stderr\n{}\n--- stdout\n{}",
        r.code,
        r.stderr,
        &r.stdout[..r.stdout.len().min(2000)]
    )
}

fn assert_no_panic(r: &Run) {
    assert!(
        !r.stderr.contains("panicked") && !r.stderr.contains("RUST_BACKTRACE"),
        "pitsil panicked: {}",
        describe(r)
    );
}

#[track_caller]
fn assert_ok(r: &Run) {
    assert_no_panic(r);
    assert_eq!(r.code, Some(0), "expected success: {}", describe(r));
}

/// Exit code 2, a `pitsil: error:` message containing every one of `needles`, no panic.
#[track_caller]
fn assert_bad(r: &Run, needles: &[&str]) {
    assert_no_panic(r);
    assert_eq!(r.code, Some(2), "expected exit code 2: {}", describe(r));
    for n in needles {
        assert!(
            r.stderr.contains(n),
            "stderr should mention {n:?}: {}",
            describe(r)
        );
    }
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bunny() -> PathBuf {
    repo_root().join("data").join("bunny.ply")
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("cannot create a temporary folder")
}

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// Names of the files in `dir`.
fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn read_indices(p: &Path) -> Vec<u32> {
    fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|l| {
            l.parse()
                .unwrap_or_else(|_| panic!("bad index line {l:?} in {}", p.display()))
        })
        .collect()
}

#[track_caller]
fn assert_ascending(v: &[u32]) {
    assert!(
        v.windows(2).all(|w| w[0] < w[1]),
        "indices are not strictly ascending"
    );
}

/// The core's SplitMix64: a tiny deterministic generator, so the generated clouds never change.
use pitsil_core::rng::SplitMix64 as SplitMix;

/// Writes x, y, z as float32 binary little-endian PLY.
fn write_binary_ply(path: &Path, pts: &[[f32; 3]]) {
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
        pts.len()
    )
    .into_bytes();
    b.reserve(pts.len() * 12);
    for p in pts {
        for c in p {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    fs::write(path, b).unwrap();
}

/// Writes an ASCII PLY with x, y, z as float and the given lines as the body.
fn write_ascii_ply(path: &Path, rows: &[String]) {
    let mut t = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
        rows.len()
    );
    for r in rows {
        t.push_str(r);
        t.push('\n');
    }
    fs::write(path, t).unwrap();
}

/// Points on a bumpy sphere of radius about 1 (float32-exact).
fn bumpy_sphere(n: usize, seed: u64) -> Vec<[f32; 3]> {
    let mut rng = SplitMix(seed);
    (0..n)
        .map(|_| {
            let z = 2.0 * rng.next_f64() - 1.0;
            let phi = std::f64::consts::TAU * rng.next_f64();
            let r = (1.0 - z * z).sqrt();
            let d = DVec3::new(r * phi.cos(), r * phi.sin(), z);
            let bump = 1.0 - 0.15 * (5.0 * d.x).sin().powi(2) * (4.0 * d.y).cos().powi(2);
            let p = d * bump;
            [p.x as f32, p.y as f32, p.z as f32]
        })
        .collect()
}

/// Parses a labels CSV into rows of five numbers, checking the header.
fn read_labels(p: &Path) -> Vec<[u32; 5]> {
    let text = fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("index,visible,pit_level,sil_level,selected"));
    lines
        .map(|l| {
            let v: Vec<u32> = l.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), 5, "labels row {l:?}");
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

/// The explicit parameters of the golden image (independent of the automatic γ).
const FIXED: [&str; 10] = [
    "--gamma-v=-1e-4",
    "--pit-e",
    "0.01,0.002,0.001",
    "--tones",
    "1,0.5,0.25",
    "--sil-e",
    "0.5,0.25,0.125",
    "--sil-tones",
    "1,0.5,0.25",
    "--quiet",
];

fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let img = pitsil::render::decode_png(bytes).expect("not an 8-bit RGB(A) PNG");
    (img.width, img.height, img.rgb)
}

// ---------------------------------------------------------------------------------------------
// 1. Flags relied on exactly
// ---------------------------------------------------------------------------------------------

#[test]
fn hull_indices_are_zero_based_ascending_one_per_line() {
    let d = tmp();
    let inp = d.path().join("cube.ply");
    // The 8 corners of a cube, the centre first so that index 0 is not a hull vertex.
    let mut pts = vec![[0.5f32, 0.5, 0.5]];
    for i in 0..8 {
        pts.push([(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32]);
    }
    write_binary_ply(&inp, &pts);
    let out = d.path().join("hull.txt");
    assert_ok(&pitsil(&["hull", &s(&inp), "--indices", &s(&out)]));
    let text = fs::read_to_string(&out).unwrap();
    assert_eq!(text, "1\n2\n3\n4\n5\n6\n7\n8\n");
    // Running again replaces the earlier output.
    fs::write(&out, "old\n").unwrap();
    assert_ok(&pitsil(&["hull", &s(&inp), "--indices", &s(&out)]));
    assert_eq!(fs::read_to_string(&out).unwrap(), text);
    // --json alone is a valid request: a summary, no file.
    let r = pitsil(&["hull", &s(&inp), "--json"]);
    assert_ok(&r);
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
    assert_eq!((v["points"].as_u64(), v["vertices"].as_u64()), (Some(9), Some(8)));
    assert_eq!(files_in(d.path()), ["cube.ply", "hull.txt"]);
}

#[test]
fn visible_gamma_radius_and_negative_value_spellings() {
    let d = tmp();
    let b = s(&bunny());
    let a = d.path().join("a.txt");
    let c = d.path().join("c.txt");
    assert_ok(&pitsil(&[
        "visible",
        &b,
        "--viewpoint",
        "-1,2,3",
        "--gamma",
        "-1e-5",
        "--indices",
        &s(&a),
    ]));
    assert_ok(&pitsil(&[
        "visible",
        &b,
        "--viewpoint=-1,2,3",
        "--gamma=-1e-5",
        &format!("--indices={}", s(&c)),
    ]));
    let va = read_indices(&a);
    assert_eq!(
        va,
        read_indices(&c),
        "both spellings of negative values must agree"
    );
    assert_eq!(fs::read(&a).unwrap(), fs::read(&c).unwrap());
    assert!(!va.is_empty() && va.len() < 35_947);
    assert_ascending(&va);
    assert!(*va.last().unwrap() < 35_947);

    // Spherical flipping.
    let r = d.path().join("r.txt");
    assert_ok(&pitsil(&[
        "visible",
        &b,
        "--viewpoint",
        "-1,2,3",
        "--radius",
        "100",
        "--indices",
        &s(&r),
    ]));
    let vr = read_indices(&r);
    assert!(!vr.is_empty() && vr.len() < 35_947);
    assert_ascending(&vr);

    // γ out of range: exit 2, clear message, nothing written.
    for g in ["1e-5", "0", "0.5", "nan"] {
        let o = d.path().join(format!("bad{g}.txt"));
        let run = pitsil(&[
            "visible",
            &b,
            "--viewpoint",
            "-1,2,3",
            &format!("--gamma={g}"),
            "--indices",
            &s(&o),
        ]);
        assert_bad(&run, &["gamma"]);
        assert!(!o.exists());
    }
    let o = d.path().join("badr.txt");
    assert_bad(
        &pitsil(&[
            "visible",
            &b,
            "--viewpoint",
            "0,0,1",
            "--radius",
            "-1",
            "--indices",
            &s(&o),
        ]),
        &["--radius"],
    );
    assert!(!o.exists());
}

#[test]
fn occluding_target_gamma_and_range() {
    let d = tmp();
    let b = s(&bunny());
    let a = d.path().join("a.txt");
    let c = d.path().join("c.txt");
    assert_ok(&pitsil(&[
        "occluding",
        &b,
        "--target",
        "-0.02,0.1,0.0",
        "--gamma",
        "0.5",
        "--indices",
        &s(&a),
    ]));
    assert_ok(&pitsil(&[
        "occluding",
        &b,
        "--target=-0.02,0.1,0.0",
        "--gamma=0.5",
        "--indices",
        &s(&c),
    ]));
    let va = read_indices(&a);
    assert_eq!(va, read_indices(&c));
    assert!(!va.is_empty() && va.len() < 35_947);
    assert_ascending(&va);
    for g in ["0", "1", "1.5", "-0.5", "-1e-5"] {
        let o = d.path().join("bad.txt");
        let run = pitsil(&[
            "occluding",
            &b,
            "--target",
            "0,0,0",
            &format!("--gamma={g}"),
            "--indices",
            &s(&o),
        ]);
        assert_bad(&run, &["gamma", "0 < gamma < 1"]);
        assert!(!o.exists());
    }
}

#[test]
fn reduce_outputs_agree_and_keep_attributes() {
    let d = tmp();
    let inp = d.path().join("attrs.ply");
    // Points of a bumpy sphere with colour and intensity, and NaN records in between.
    let pts = bumpy_sphere(3000, 7);
    let nan_rows = [5usize, 1000, 2999];
    let mut text = format!(
        "ply\nformat ascii 1.0\ncomment test cloud\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty float intensity\nend_header\n",
        pts.len()
    );
    for (i, p) in pts.iter().enumerate() {
        let (x, y, z) = if nan_rows.contains(&i) {
            ("nan".to_string(), p[1].to_string(), "nan".to_string())
        } else {
            (p[0].to_string(), p[1].to_string(), p[2].to_string())
        };
        text.push_str(&format!(
            "{x} {y} {z} {} {} {} {}\n",
            i % 256,
            (i * 7) % 256,
            (i * 13) % 256,
            i as f32 * 0.25
        ));
    }
    fs::write(&inp, &text).unwrap();
    let out = d.path().join("out.ply");
    let idx = d.path().join("idx.txt");
    let labels = d.path().join("labels.csv");
    let run = pitsil(&[
        "reduce",
        &s(&inp),
        "--viewpoint",
        "0.3,0.2,4",
        "--seed",
        "5",
        "-o",
        &s(&out),
        "--ascii",
        "--indices",
        &s(&idx),
        "--labels",
        &s(&labels),
    ]);
    assert_ok(&run);

    // Labels: one row per record, index column 0..n, NaN records all zeros.
    let rows = read_labels(&labels);
    assert_eq!(rows.len(), pts.len());
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0] as usize, i);
        assert!(r[1] <= 1 && r[4] <= 1 && r[2] <= 3 && r[3] <= 3, "row {r:?}");
        if r[4] == 1 {
            assert!(
                r[1] == 1 && (r[2] > 0 || r[3] > 0),
                "selected: visible and a pit or silhouette: {r:?}"
            );
        }
    }
    for &i in &nan_rows {
        assert_eq!(rows[i], [i as u32, 0, 0, 0, 0], "non-finite record {i}");
    }
    // --indices equals the rows with selected = 1.
    let sel: Vec<u32> = rows.iter().filter(|r| r[4] == 1).map(|r| r[0]).collect();
    let ind = read_indices(&idx);
    assert!(!ind.is_empty() && ind.len() < pts.len());
    assert_eq!(ind, sel);

    // -o keeps every vertex property, for exactly the selected records, in file order.
    let o = fs::read_to_string(&out).unwrap();
    let (header, body) = o.split_once("end_header\n").expect("PLY header");
    let props: Vec<&str> = header
        .lines()
        .filter_map(|l| l.strip_prefix("property "))
        .map(|l| l.split_whitespace().last().unwrap())
        .collect();
    assert_eq!(
        props,
        ["x", "y", "z", "red", "green", "blue", "intensity"],
        "{header}"
    );
    assert!(
        header.contains(&format!("element vertex {}", ind.len())),
        "{header}"
    );
    let body_rows: Vec<Vec<f64>> = body
        .lines()
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(body_rows.len(), ind.len());
    for (row, &i) in body_rows.iter().zip(&ind) {
        let i = i as usize;
        let want = [
            pts[i][0] as f64,
            pts[i][1] as f64,
            pts[i][2] as f64,
            (i % 256) as f64,
            ((i * 7) % 256) as f64,
            ((i * 13) % 256) as f64,
            (i as f32 * 0.25) as f64,
        ];
        assert_eq!(row.len(), 7);
        for (k, (&g, &w)) in row.iter().zip(&want).enumerate() {
            assert!(
                (g - w).abs() <= 1e-6 * w.abs().max(1.0),
                "record {i}, property {}: {g} vs {w}",
                props[k]
            );
        }
    }

    // The default binary output has the same properties.
    let bin = d.path().join("out_bin.ply");
    assert_ok(&pitsil(&[
        "reduce",
        &s(&inp),
        "--viewpoint",
        "0.3,0.2,4",
        "--seed",
        "5",
        "-o",
        &s(&bin),
    ]));
    let bytes = fs::read(&bin).unwrap();
    let end = bytes.windows(11).position(|w| w == b"end_header\n").unwrap();
    let h = String::from_utf8_lossy(&bytes[..end]);
    assert!(h.contains("binary_little_endian"));
    for p in ["red", "green", "blue", "intensity"] {
        assert!(
            h.lines().any(|l| l.starts_with("property") && l.ends_with(p)),
            "{h}"
        );
    }
    assert!(h.contains(&format!("element vertex {}", ind.len())));
}

#[test]
fn reduce_seed_and_thread_count() {
    let d = tmp();
    let b = s(&bunny());
    let run_with = |tag: &str, seed: &str, threads: &str| -> [Vec<u8>; 3] {
        let o = d.path().join(format!("{tag}.ply"));
        let i = d.path().join(format!("{tag}.txt"));
        let l = d.path().join(format!("{tag}.csv"));
        let mut args: Vec<String> = [
            "reduce",
            &b,
            "--viewpoint",
            "0,0.1,1",
            "--seed",
            seed,
            "-o",
            &s(&o),
            "--indices",
            &s(&i),
            "--labels",
            &s(&l),
        ]
        .iter()
        .map(|x| x.to_string())
        .collect();
        args.extend(FIXED.iter().map(|x| x.to_string()));
        assert_ok(&pitsil_env(&args, "RAYON_NUM_THREADS", threads));
        [
            fs::read(&o).unwrap(),
            fs::read(&i).unwrap(),
            fs::read(&l).unwrap(),
        ]
    };
    let a = run_with("a", "1", "2");
    let a2 = run_with("a2", "1", "2");
    let one = run_with("one", "1", "1");
    let other = run_with("other", "2", "2");
    assert!(a == a2, "the same seed must give identical outputs");
    assert!(
        a == one,
        "RAYON_NUM_THREADS=1 and =2 must give byte-identical outputs"
    );
    assert_ne!(a[1], other[1], "another seed must select differently");
    // Both selections are of similar size (same parameters, different draws).
    let (na, nb) = (
        a[1].split(|&c| c == b'\n').count(),
        other[1].split(|&c| c == b'\n').count(),
    );
    assert!((na as f64 / nb as f64 - 1.0).abs() < 0.1, "{na} vs {nb}");
}

#[test]
fn reduce_preview_keeps_points_of_the_subsample_only() {
    let d = tmp();
    let b = s(&bunny());
    let run = |factor: &str, tag: &str| -> Vec<u32> {
        let i = d.path().join(format!("{tag}.txt"));
        let r = pitsil(&[
            "reduce",
            &b,
            "--viewpoint",
            "0,0.1,0.6",
            "--seed",
            "4",
            "--preview",
            factor,
            "--indices",
            &s(&i),
        ]);
        assert_ok(&r);
        read_indices(&i)
    };
    let full = run("1", "full");
    let preview = run("16", "preview");
    // The bunny's records are all finite, so file indices are point indices.
    let subsample = pitsil_core::progressive::preview_indices(35_947, 16, 4);
    assert!(preview.iter().all(|i| subsample.binary_search(i).is_ok()));
    assert_ascending(&preview);
    let (fp, ff) = (
        preview.len() as f64 / subsample.len() as f64,
        full.len() as f64 / 35_947.0,
    );
    assert!(
        (fp / ff - 1.0).abs() < 0.25,
        "preview keeps {fp:.3}, full {ff:.3}"
    );
    assert_ne!(run("16", "again"), Vec::<u32>::new());
    assert_eq!(run("16", "again2"), preview, "a preview is deterministic");
    assert_bad(
        &pitsil(&[
            "reduce",
            &b,
            "--preview",
            "0",
            "--indices",
            &s(&d.path().join("x.txt")),
        ]),
        &["--preview 0"],
    );
}

#[test]
fn render_writes_png_panels() {
    let d = tmp();
    let out = d.path().join("panels.png");
    assert_ok(&pitsil(&[
        "render",
        &s(&bunny()),
        "--viewpoint",
        "0,0.1,1",
        "--gamma-v=-1e-4",
        "--size",
        "64",
        "-o",
        &s(&out),
    ]));
    let bytes = fs::read(&out).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h, rgb) = decode_png(&bytes);
    assert!(w >= 4 * 64 && h >= 64, "{w}x{h}");
    assert!(rgb.iter().any(|&c| c < 128), "the panels should have dark dots");
    assert_eq!(files_in(d.path()), ["panels.png"]);
}

#[test]
fn info_json_counts() {
    let r = pitsil(&["info", &s(&bunny()), "--json"]);
    assert_ok(&r);
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).expect("one JSON object");
    assert_eq!(v["points"], 35_947);
    assert_eq!(v["finite"], 35_947);
    assert_eq!(r.stdout.trim().lines().count(), 1);

    let Some(sh) = pitsil_test_data::shared_data() else {
        return;
    };
    // README: organized 640x480 stereo frame, 209,280 valid (finite) pixels.
    let r = pitsil(&[
        "info",
        &s(&sh.join("pcl_table_scene_mug_stereo_textured.pcd")),
        "--json",
    ]);
    assert_ok(&r);
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).expect("one JSON object");
    assert!(v.is_object());
    assert_eq!(v["points"], 307_200);
    assert_eq!(v["finite"], 209_280);
}

// ---------------------------------------------------------------------------------------------
// 2. Hull indices against exact references
// ---------------------------------------------------------------------------------------------

#[test]
fn hull_matches_brute_force_on_lattice_and_random_points() {
    let d = tmp();
    let mut rng = SplitMix(42);
    let mut pts: Vec<[f32; 3]> = Vec::new();
    // A 3x3x3 lattice: corners extreme; edge, face and centre points are not (degenerate cases).
    for i in 0..27 {
        pts.push([(i % 3) as f32, ((i / 3) % 3) as f32, (i / 9) as f32]);
    }
    // Random points in and around the lattice, on a 1/64 grid so float32 holds them exactly.
    for _ in 0..28 {
        let c = |r: &mut SplitMix| ((r.next_f64() * 3.0 - 0.5) * 64.0).round() as f32 / 64.0;
        pts.push([c(&mut rng), c(&mut rng), c(&mut rng)]);
    }
    // Exact duplicates of a corner and of an inner point.
    pts.push([2.0, 2.0, 2.0]);
    pts.push([1.0, 1.0, 1.0]);
    let inp = d.path().join("lattice.ply");
    write_binary_ply(&inp, &pts);
    let out = d.path().join("hull.txt");
    assert_ok(&pitsil(&["hull", &s(&inp), "--indices", &s(&out)]));
    let got = read_indices(&out);
    assert_ascending(&got);
    let p64: Vec<DVec3> = pts
        .iter()
        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect();
    let want: Vec<u32> = (0..p64.len())
        .filter(|&i| is_extreme_brute_force(&p64, i))
        .map(|i| i as u32)
        .collect();
    assert_eq!(got, want);
}

#[test]
fn hull_of_a_larger_cloud_is_validated() {
    let d = tmp();
    // Above the hull's presort threshold (4096 points): the in-place sort and its way back to
    // file indices are exercised.
    let pts = bumpy_sphere(6000, 3);
    let inp = d.path().join("sphere.ply");
    write_binary_ply(&inp, &pts);
    let idx = d.path().join("hull.txt");
    let tri = d.path().join("tri.txt");
    let r = pitsil(&[
        "hull",
        &s(&inp),
        "--indices",
        &s(&idx),
        "--triangles",
        &s(&tri),
        "--json",
    ]);
    assert_ok(&r);
    let got = read_indices(&idx);
    let triangles: Vec<[u32; 3]> = fs::read_to_string(&tri)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<u32> = l.split(' ').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let p64: Vec<DVec3> = pts
        .iter()
        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect();
    let hull = pitsil_core::ConvexHull {
        vertices: got.clone(),
        triangles,
    };
    check_hull(&p64, &hull).expect("the CLI's hull must pass the validator");
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
    assert_eq!(v["vertices"], got.len());
    assert_eq!(v["points"], 6000);
}

// ---------------------------------------------------------------------------------------------
// 3. Errors: exit code 2, a message naming the file and the problem, no output, no panic
// ---------------------------------------------------------------------------------------------

/// Runs `reduce IN ... -o`, `--indices`, `--labels` into a fresh folder and expects exit code 2
/// with `needles` in the message and no file in that folder afterwards.
#[track_caller]
fn expect_reduce_error(input: &Path, extra: &[&str], needles: &[&str]) {
    let d = tmp();
    let mut args: Vec<String> = vec![
        "reduce".into(),
        s(input),
        "-o".into(),
        s(&d.path().join("out.ply")),
        "--indices".into(),
        s(&d.path().join("out.txt")),
        "--labels".into(),
        s(&d.path().join("out.csv")),
    ];
    if !extra.iter().any(|a| a.starts_with("--viewpoint")) {
        args.extend(["--viewpoint".into(), "1,2,3".into()]);
    }
    args.extend(extra.iter().map(|x| x.to_string()));
    let r = pitsil(&args);
    assert_bad(&r, needles);
    assert!(
        files_in(d.path()).is_empty(),
        "output left behind: {:?}",
        files_in(d.path())
    );
}

#[test]
fn errors_on_bad_input_files() {
    let d = tmp();
    let dir = d.path();
    let p = |n: &str| dir.join(n);

    expect_reduce_error(&p("missing.ply"), &[], &["missing.ply", "no such file"]);
    fs::create_dir(p("folder.ply")).unwrap();
    expect_reduce_error(&p("folder.ply"), &[], &["folder.ply", "directory"]);
    fs::write(p("empty.ply"), b"").unwrap();
    expect_reduce_error(&p("empty.ply"), &[], &["empty.ply", "empty"]);
    fs::write(p("cloud.foo"), b"1 2 3\n").unwrap();
    expect_reduce_error(&p("cloud.foo"), &[], &["cloud.foo", "unknown", "format"]);

    // Truncated binary PLY and a header count larger than the data.
    let pts = bumpy_sphere(100, 1);
    write_binary_ply(&p("full.ply"), &pts);
    let full = fs::read(p("full.ply")).unwrap();
    fs::write(p("truncated.ply"), &full[..full.len() - 7]).unwrap();
    expect_reduce_error(&p("truncated.ply"), &[], &["truncated.ply", "truncated"]);
    let text = String::from_utf8_lossy(&full[..200]).replace("vertex 100", "vertex 250");
    let cut = text.find("end_header\n").unwrap() + 11;
    let mut more = text.as_bytes()[..cut].to_vec();
    more.extend_from_slice(&full[full.windows(11).position(|w| w == b"end_header\n").unwrap() + 11..]);
    fs::write(p("count.ply"), &more).unwrap();
    expect_reduce_error(&p("count.ply"), &[], &["count.ply", "250"]);

    // Text where numbers belong: the message has the line.
    let mut rows: Vec<String> = (0..10).map(|i| format!("{i} {} {}", i * i, i % 3)).collect();
    rows[4] = "4 abc 1".into();
    write_ascii_ply(&p("text.ply"), &rows);
    expect_reduce_error(&p("text.ply"), &[], &["text.ply", "abc", "line 12"]);
    fs::write(p("text.xyz"), "0 0 0\n1 0 0\n0 1 x\n0 0 1\n").unwrap();
    expect_reduce_error(&p("text.xyz"), &[], &["text.xyz", "line 3"]);

    // Missing coordinates.
    fs::write(
        p("noz.ply"),
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nend_header\n0 0\n1 1\n",
    )
    .unwrap();
    expect_reduce_error(&p("noz.ply"), &[], &["noz.ply", "no z"]);
    fs::write(
        p("noxyz.ply"),
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nproperty float b\nproperty float c\nend_header\n0 0 0\n",
    )
    .unwrap();
    expect_reduce_error(&p("noxyz.ply"), &[], &["noxyz.ply", "no x"]);

    // No finite point.
    write_ascii_ply(
        &p("nan.ply"),
        &["nan 0 0".into(), "1 nan 0".into(), "0 1 inf".into()],
    );
    expect_reduce_error(
        &p("nan.ply"),
        &[],
        &["nan.ply", "no point with finite coordinates"],
    );
}

#[test]
fn errors_on_bad_arguments() {
    let b = bunny();
    for (extra, needles) in [
        (vec!["--viewpoint", "1,2"], vec!["--viewpoint", "three numbers"]),
        (vec!["--viewpoint", "a,b,c"], vec!["--viewpoint", "'a'"]),
        (vec!["--viewpoint", "1,2,nan"], vec!["--viewpoint", "finite"]),
        (vec!["--view", "1"], vec!["--view"]),
        (vec!["--pit-e", "0"], vec!["--pit-e", "0 < e <= 1"]),
        (vec!["--pit-e", "0.1,2,0.01"], vec!["--pit-e", "2"]),
        (vec!["--tones", "2"], vec!["--tones", "tone 2"]),
        (vec!["--tones", "1,0.5"], vec!["--tones", "one tone per level"]),
        (vec!["--sil-e=-1,0.5,0.25"], vec!["--sil-e"]),
        (vec!["--sil-tones", "1,0.5,-1"], vec!["--sil-tones"]),
        (vec!["--gamma-v", "1"], vec!["--gamma-v", "< 0"]),
        (vec!["--gamma-v", "x"], vec!["--gamma-v"]),
        (vec!["--gamma-v=0"], vec!["--gamma-v"]),
        (vec!["--seed", "x"], vec!["--seed"]),
        (vec!["--format", "foo"], vec!["--format", "foo"]),
    ] {
        expect_reduce_error(&b, &extra, &needles);
    }
    let d = tmp();
    for size in ["0", "100000"] {
        let png = s(&d.path().join("x.png"));
        expect_reduce_error(&b, &["--size", size, "--render", &png], &["--size"]);
        assert!(files_in(d.path()).is_empty());
    }
    // Nothing to write.
    assert_bad(
        &pitsil(&["reduce", &s(&b), "--viewpoint", "0,0,1"]),
        &["nothing to write"],
    );

    // An output folder that does not exist.
    let nowhere = d.path().join("no").join("such").join("out.ply");
    assert_bad(
        &pitsil(&["reduce", &s(&b), "--viewpoint", "0,0,1", "-o", &s(&nowhere)]),
        &["out.ply", "does not exist"],
    );
    assert!(files_in(d.path()).is_empty());
    // A folder as the output.
    assert_bad(
        &pitsil(&["reduce", &s(&b), "--viewpoint", "0,0,1", "-o", &s(d.path())]),
        &["directory"],
    );
    // The same path twice.
    let twice = d.path().join("twice.txt");
    assert_bad(
        &pitsil(&[
            "reduce",
            &s(&b),
            "--viewpoint",
            "0,0,1",
            "--indices",
            &s(&twice),
            "--labels",
            &s(&twice),
        ]),
        &["twice.txt"],
    );
    assert!(files_in(d.path()).is_empty());
    // Output formats pitsil cannot write are refused before any work, and nothing is left.
    for ext in ["foo", "e57", "pcd"] {
        let o = d.path().join(format!("out.{ext}"));
        let i = d.path().join("idx.txt");
        let r = pitsil(&[
            "reduce",
            &s(&b),
            "--viewpoint",
            "0,0,1",
            "--indices",
            &s(&i),
            "-o",
            &s(&o),
        ]);
        assert_bad(&r, &[&format!("out.{ext}"), "format"]);
        assert!(files_in(d.path()).is_empty());
    }
}

#[test]
fn refuses_to_write_over_the_input() {
    let d = tmp();
    let inp = d.path().join("in.ply");
    fs::copy(bunny(), &inp).unwrap();
    let before = fs::read(&inp).unwrap();
    let sub = d.path().join("sub");
    fs::create_dir(&sub).unwrap();
    let other_spelling = sub.join("..").join("in.ply");
    for (cmdline, out) in [
        (vec!["reduce", "--viewpoint", "0,0,1", "-o"], inp.clone()),
        (
            vec!["reduce", "--viewpoint", "0,0,1", "--indices"],
            other_spelling.clone(),
        ),
        (vec!["visible", "--viewpoint", "0,0,1", "-o"], inp.clone()),
        (
            vec!["render", "--viewpoint", "0,0,1", "-o"],
            other_spelling.clone(),
        ),
        (vec!["hull", "--indices"], inp.clone()),
    ] {
        let mut args: Vec<String> = vec![cmdline[0].into(), s(&inp)];
        args.extend(cmdline[1..].iter().map(|x| x.to_string()));
        args.push(s(&out));
        assert_bad(&pitsil(&args), &["in.ply", "input"]);
        assert_eq!(fs::read(&inp).unwrap(), before, "the input was changed");
    }
    assert_eq!(files_in(d.path()), ["in.ply", "sub"]);
}

/// Files of `edge_cases/` that pitsil cannot use, with a word the message must contain and
/// whether `info` already fails (`plyrs_empty_ok_ascii.ply` is a valid PLY with no vertex:
/// `info` describes it, the commands that need points refuse it).
const MALFORMED: [(&str, &str, bool); 10] = [
    ("pdal_bunny_8.pts", "count", true),
    ("pdal_missingheader.pcd", "header", true),
    ("pdal_no_vertex.ply", "vertex", true),
    ("pdal_sized_dims.ply", "no z", true),
    ("pdal_unsized_dims.ply", "no z", true),
    ("plyrs_all_atomic_types_ok_ascii.ply", "vertex", true),
    ("plyrs_empty_ok_ascii.ply", "no point", false),
    ("plyrs_exponent_values_ok_ascii.ply", "no z", true),
    ("plyrs_header_min_ok_ascii.ply", "vertex", true),
    ("plyrs_leading_spaces_ok_ascii.ply", "no z", true),
];

#[test]
fn edge_cases_load_or_fail_cleanly() {
    let Some(sh) = pitsil_test_data::shared_data() else {
        return;
    };
    let dir = sh.join("edge_cases");
    let mut names: Vec<String> = files_in(&dir);
    names.retain(|n| !n.starts_with('.'));
    assert!(
        names.len() >= 20,
        "edge_cases/ should hold the malformed files: {names:?}"
    );
    for (name, _, _) in MALFORMED {
        assert!(names.iter().any(|n| n == name), "{name} missing from edge_cases/");
    }
    for name in &names {
        let path = dir.join(name);
        let malformed = MALFORMED.iter().find(|(n, _, _)| n == name);
        let info = pitsil(&["info", &s(&path), "--json"]);
        match malformed {
            Some((_, word, info_fails)) => {
                if *info_fails {
                    assert_bad(&info, &[name, word]);
                } else {
                    assert_ok(&info);
                }
                expect_reduce_error(&path, &[], &[name, word]);
            }
            None => {
                assert_ok(&info);
                let v: serde_json::Value = serde_json::from_str(info.stdout.trim())
                    .unwrap_or_else(|e| panic!("{name}: info --json is not JSON: {e}"));
                assert!(v["points"].as_u64().unwrap() >= 1, "{name}: {v}");
                // Valid files: every command answers or fails cleanly (few points, coplanar, ...).
                let d = tmp();
                let out = d.path().join("out.ply");
                let r = pitsil(&["reduce", &s(&path), "--view", "10,20", "-o", &s(&out), "-q"]);
                assert_no_panic(&r);
                match r.code {
                    Some(0) => assert!(out.is_file(), "{name}"),
                    Some(2) => {
                        assert!(r.stderr.contains(name.as_str()), "{name}: {}", describe(&r));
                        assert!(files_in(d.path()).is_empty(), "{name}");
                    }
                    _ => panic!("{name}: {}", describe(&r)),
                }
            }
        }
    }
}

#[test]
fn odd_but_valid_inputs_never_panic() {
    let d = tmp();
    let mut rng = SplitMix(9);
    let mut files: Vec<(PathBuf, Vec<String>)> = Vec::new();
    let mut add = |name: &str, rows: Vec<String>| {
        let p = d.path().join(name);
        write_ascii_ply(&p, &rows);
        files.push((p, rows));
    };
    add("identical.ply", vec!["1 2 3".to_string(); 50]);
    add("three.ply", vec!["0 0 0".into(), "1 0 0".into(), "0 1 0".into()]);
    add("one.ply", vec!["0.5 0.5 0.5".into()]);
    add(
        "coplanar.ply",
        (0..200)
            .map(|_| format!("{} {} 0.5", rng.next_f64(), rng.next_f64()))
            .collect(),
    );
    add(
        "collinear.ply",
        (0..100).map(|i| format!("{i} {} {}", 2 * i, 3 * i)).collect(),
    );
    add(
        "huge.ply",
        (0..200)
            .map(|_| {
                format!(
                    "{:e} {:e} {:e}",
                    rng.next_f64() * 1e300,
                    rng.next_f64() * 1e300,
                    rng.next_f64() * 1e300
                )
            })
            .collect(),
    );
    add(
        "tiny.ply",
        (0..200)
            .map(|_| {
                format!(
                    "{:e} {:e} {:e}",
                    rng.next_f64() * 1e-300,
                    rng.next_f64() * 1e-300,
                    rng.next_f64() * 1e-300
                )
            })
            .collect(),
    );
    // PLY float properties are float32: use a double PLY for the extreme magnitudes.
    for (p, rows) in &files {
        if p.ends_with("huge.ply") || p.ends_with("tiny.ply") {
            let t = format!(
                "ply\nformat ascii 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nend_header\n{}\n",
                rows.len(),
                rows.join("\n")
            );
            fs::write(p, t).unwrap();
        }
    }
    for (p, _) in &files {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        for args in [
            vec!["hull", "IN", "--indices", "OUT.txt"],
            vec!["visible", "IN", "--viewpoint", "0,0,5", "--indices", "OUT.txt"],
            vec!["visible", "IN", "--indices", "OUT.txt"],
            vec![
                "occluding",
                "IN",
                "--target",
                "0,0,5",
                "--gamma",
                "0.5",
                "--indices",
                "OUT.txt",
            ],
            vec![
                "reduce",
                "IN",
                "--viewpoint",
                "0,0,5",
                "-o",
                "OUT.ply",
                "--labels",
                "OUT.csv",
            ],
            vec![
                "render",
                "IN",
                "--viewpoint",
                "0,0,5",
                "--size",
                "32",
                "-o",
                "OUT.png",
            ],
            vec!["info", "IN", "--json"],
        ] {
            let out = tmp();
            let args: Vec<String> = args
                .iter()
                .map(|a| match *a {
                    "IN" => s(p),
                    x if x.starts_with("OUT") => s(&out.path().join(x)),
                    x => x.to_string(),
                })
                .collect();
            let r = pitsil(&args);
            assert_no_panic(&r);
            match r.code {
                Some(0) => {
                    let n = args.iter().filter(|a| a.contains("OUT")).count();
                    assert_eq!(files_in(out.path()).len(), n, "{name} {args:?}");
                }
                Some(2) => {
                    assert!(
                        r.stderr.contains("pitsil: error: ") && r.stderr.contains(&name),
                        "{name} {args:?}: {}",
                        describe(&r)
                    );
                    assert!(files_in(out.path()).is_empty(), "{name} {args:?}");
                }
                _ => panic!("{name} {args:?}: {}", describe(&r)),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Interruption
// ---------------------------------------------------------------------------------------------

/// Whether the `kill` command is there (the SIGINT tests need it); says so when it is not.
fn have_kill() -> bool {
    let ok = Command::new("kill").arg("-l").output().is_ok();
    if !ok {
        println!("skipped: no `kill` command");
    }
    ok
}

/// Sends SIGINT to `child`.
fn sigint(child: &std::process::Child) {
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
}

#[test]
fn sigint_leaves_no_partial_output() {
    if !have_kill() {
        return;
    }
    let d = tmp();
    let inp = d.path().join("big.ply");
    write_binary_ply(&inp, &bumpy_sphere(2_000_000, 11));
    let outdir = d.path().join("out");
    fs::create_dir(&outdir).unwrap();
    // An output from an earlier run must survive an interrupted one unchanged.
    fs::write(outdir.join("out.csv"), "old\n").unwrap();
    // Interrupt at a few moments: while reading / computing, and later.
    for delay_ms in [300u64, 1500] {
        let child = cmd()
            .args([
                "reduce",
                &s(&inp),
                "--viewpoint",
                "0,0,5",
                "-o",
                &s(&outdir.join("out.ply")),
                "--indices",
                &s(&outdir.join("out.txt")),
                "--labels",
                &s(&outdir.join("out.csv")),
                "--render",
                &s(&outdir.join("out.png")),
                "--size",
                "64",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        sigint(&child);
        let t = Instant::now();
        let out = child.wait_with_output().unwrap();
        assert!(
            t.elapsed() < Duration::from_secs(10),
            "pitsil did not stop on SIGINT"
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert_eq!(out.status.code(), Some(130), "after {delay_ms} ms: {stderr}");
        assert!(stderr.contains("interrupted"), "{stderr}");
        // Only the labels file from before is there, with its old content.
        let left = files_in(&outdir);
        assert_eq!(left, ["out.csv"], "after {delay_ms} ms, files left: {left:?}");
        assert_eq!(fs::read_to_string(outdir.join("out.csv")).unwrap(), "old\n");
    }
}

#[test]
fn sigint_while_pitsil_io_writes_removes_the_temporaries() {
    if !have_kill() {
        return;
    }
    let d = tmp();
    let inp = d.path().join("cap.ply");
    // A hemisphere facing the viewer: nearly every point is visible, so the ASCII output is
    // large and takes a while to write.
    let cap: Vec<[f32; 3]> = bumpy_sphere(1_000_000, 5)
        .into_iter()
        .map(|p| [p[0], p[1], p[2].abs()])
        .collect();
    write_binary_ply(&inp, &cap);
    let outdir = d.path().join("out");
    fs::create_dir(&outdir).unwrap();
    let mut child = cmd()
        .args([
            "visible",
            &s(&inp),
            "--viewpoint",
            "0,0,50",
            "--gamma=-1e-3",
            "--ascii",
            "-o",
            &s(&outdir.join("out.ply")),
            "--indices",
            &s(&outdir.join("out.txt")),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until a staged temporary (`.out.ply.tmp-PID-N.ply`, which pitsil-io fills) appears.
    let t = Instant::now();
    let mut seen = Vec::new();
    while t.elapsed() < Duration::from_secs(30) {
        seen = files_in(&outdir);
        if seen.iter().any(|n| n.contains(".tmp-")) || child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(
        seen.iter().any(|n| n.contains(".tmp-")),
        "never saw a staged temporary file (saw {seen:?}); the test needs a slower write"
    );
    sigint(&child);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    let left = files_in(&outdir);
    assert!(
        left.is_empty(),
        "files left after SIGINT while writing: {left:?} (saw {seen:?})"
    );
}

// ---------------------------------------------------------------------------------------------
// 5. Golden image of the reduced bunny
// ---------------------------------------------------------------------------------------------

#[test]
fn golden_bunny_reduce() {
    let d = tmp();
    let out = d.path().join("bunny.png");
    let mut args: Vec<String> = [
        "reduce",
        &s(&bunny()),
        "--viewpoint",
        "0,0.1,1",
        "--seed",
        "1",
        "--render",
        &s(&out),
        "--size",
        "256",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    args.extend(FIXED.iter().map(|x| x.to_string()));
    assert_ok(&pitsil(&args));
    let got = pitsil::render::decode_png(&fs::read(&out).unwrap()).unwrap();
    assert_eq!((got.width, got.height), (256, 256));
    let dark = got.rgb.chunks(3).filter(|p| p[0] < 128).count();
    assert!(
        dark > 2000,
        "the image should show the bunny ({dark} dark pixels)"
    );
    // Exact: with a fixed γv the reduction, the seeded draws and the drawing are a
    // deterministic function of the file (no timing or thread dependence, exact predicates),
    // so any changed pixel is a changed result.
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/bunny_reduce.png");
    common::check_golden(&golden, &got, common::Tolerance::Exact);
}

// ---------------------------------------------------------------------------------------------
// 6. Help texts
// ---------------------------------------------------------------------------------------------

/// Every option of each subcommand, with the text its help must show as its default
/// (`None`: no default, e.g. an output that is only written when asked for, or a switch).
fn expected_flags(sub: &str) -> Vec<(&'static str, Option<&'static str>)> {
    let input = vec![
        ("--format", Some("default: from the extension")),
        ("--bin-columns", Some("default 4")),
        ("--quiet", None),
        ("--help", None),
        ("--version", None),
    ];
    let view = vec![
        ("--viewpoint", Some("default: the --view default, 0,0,1.5")),
        ("--view", Some("default: 0,0,1.5")),
        (
            "--up",
            Some("default: from the file: z for LAS/LAZ, E57, PTX and BIN"),
        ),
    ];
    let draw = vec![
        ("--dot-size", Some("default: automatic")),
        ("--color-by", Some("default: none")),
    ];
    let params = vec![
        ("--gamma-v", Some("default: auto")),
        ("--preset", Some("default: auto")),
        ("--pit-e", Some("default: 0.01,0.002,0.001")),
        ("--tones", Some("default: 1,0.5,0.25")),
        ("--sil-e", Some("default: 1,0.5,0.25")),
        ("--sil-tones", Some("default: 1,0.5,0.25")),
        ("--seed", Some("default: 0")),
        ("--range", None),
        ("--no-range", None),
    ];
    let out = vec![("--output", None), ("--indices", None), ("--ascii", None)];
    let mut v = input;
    match sub {
        "reduce" => {
            v.extend(view);
            v.extend(params);
            v.extend(out);
            v.extend([
                ("--labels", None),
                ("--with-labels", None),
                ("--render", None),
                ("--size", Some("default: 1024")),
                ("--json", None),
                ("--preview", Some("default: 1")),
            ]);
            v.extend(draw);
        }
        "visible" => {
            v.extend(view);
            v.extend([
                ("--gamma", Some("default: automatic")),
                ("--radius", Some("default: none")),
                ("--json", None),
            ]);
            v.extend(out);
        }
        "occluding" => {
            v.extend([("--target", None), ("--gamma", None), ("--json", None)]);
            v.extend(out);
        }
        "hull" => v.extend([("--indices", None), ("--triangles", None), ("--json", None)]),
        "render" => {
            v.extend(view);
            v.extend(params);
            v.extend([("--output", None), ("--size", Some("default: 640"))]);
            v.extend(draw);
        }
        "info" => v.push(("--json", None)),
        "turntable" => {
            v.extend(params);
            v.extend(draw);
            v.extend([
                (
                    "--up",
                    Some("default: from the file: z for LAS/LAZ, E57, PTX and BIN"),
                ),
                ("--output", None),
                ("--frames", Some("default: 36")),
                ("--elevation", Some("default: 20")),
                ("--distance", Some("default: 1.5")),
                ("--size", Some("default: 512")),
                ("--fps", Some("default: 12")),
                ("--json", None),
            ]);
        }
        _ => unreachable!(),
    }
    v
}

/// The flag an option line of a help text starts with (`-o, --output <OUT>` gives `--output`).
fn option_of(line: &str) -> Option<&str> {
    let t = line.trim_start();
    let b = t.as_bytes();
    let t = if b.len() > 4 && b[0] == b'-' && b[1].is_ascii_alphanumeric() && t[2..].starts_with(", --") {
        &t[4..]
    } else {
        t
    };
    if t.starts_with("--") {
        t.split([' ', '=']).next()
    } else {
        None
    }
}

/// The description of `flag` in a long help text: from its line to the next option line.
fn help_entry<'a>(help: &'a str, flag: &str) -> Option<&'a str> {
    let lines: Vec<&str> = help.lines().collect();
    let start = lines.iter().position(|l| option_of(l) == Some(flag))?;
    let end = (start + 1..lines.len())
        .find(|&i| option_of(lines[i]).is_some())
        .unwrap_or(lines.len());
    let from = lines[..start].iter().map(|l| l.len() + 1).sum::<usize>();
    let to = lines[..end]
        .iter()
        .map(|l| l.len() + 1)
        .sum::<usize>()
        .min(help.len());
    Some(&help[from..to])
}

#[test]
fn help_mentions_every_flag_with_its_default() {
    let top = pitsil(&["--help"]);
    assert_ok(&top);
    for sub in [
        "reduce",
        "visible",
        "occluding",
        "hull",
        "render",
        "info",
        "turntable",
    ] {
        assert!(top.stdout.contains(sub), "pitsil --help should list {sub}");
        let r = pitsil(&[sub, "--help"]);
        assert_ok(&r);
        let help = r.stdout.clone();
        let expected = expected_flags(sub);
        for (flag, default) in &expected {
            let entry = help_entry(&help, flag)
                .unwrap_or_else(|| panic!("`pitsil {sub} --help` does not list {flag}:\n{help}"));
            if let Some(d) = default {
                let flat = entry.split_whitespace().collect::<Vec<_>>().join(" ");
                assert!(
                    flat.contains(d),
                    "`pitsil {sub} --help`: {flag} should say {d:?}:\n{entry}"
                );
            }
        }
        // Every option the help lists is in the table above (new flags need a default or None).
        for flag in help.lines().filter_map(option_of) {
            assert!(
                expected.iter().any(|(f, _)| *f == flag),
                "`pitsil {sub} --help` lists {flag}, which this test does not know"
            );
        }
    }
}

#[test]
fn help_defaults_match_the_defaults_used() {
    let r = pitsil(&["reduce", &s(&bunny()), "--viewpoint", "0,0.1,1", "--json", "-q"]);
    assert_ok(&r);
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
    let p = &v["parameters"];
    let list = |k: &str| -> String {
        p[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap().to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let help = pitsil(&["reduce", "--help"]).stdout;
    for (flag, key) in [
        ("--pit-e", "pit_e"),
        ("--tones", "pit_tones"),
        ("--sil-e", "sil_e"),
        ("--sil-tones", "sil_tones"),
    ] {
        let entry = help_entry(&help, flag).unwrap();
        let want = format!("[default: {}]", list(key));
        assert!(
            entry
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
                .contains(&want),
            "{flag}: help says {entry:?} but the run used {want}"
        );
    }
    assert_eq!(p["seed"], 0);
    assert_eq!(p["gamma_v_mode"], "auto");
    // Unique viewpoint and a JSON-only run write nothing.
    assert_eq!(v["points"], 35_947);
    let sel = v["selected"].as_u64().unwrap();
    assert!(sel > 0 && sel < 35_947);
}

// ---------------------------------------------------------------------------------------------
// 7. Up axis, vector drawings, turntable
// ---------------------------------------------------------------------------------------------

/// A Z-up "tower" as LAS: a vertical cylinder of radius 1 and height 10 on a 6 x 6 ground patch.
fn z_up_tower(dir: &Path) -> PathBuf {
    let mut rng = SplitMix(7);
    let mut pts = Vec::new();
    for _ in 0..3000 {
        let a = std::f64::consts::TAU * rng.next_f64();
        pts.push([a.cos(), a.sin(), 10.0 * rng.next_f64()]);
    }
    for _ in 0..1000 {
        pts.push([6.0 * rng.next_f64() - 3.0, 6.0 * rng.next_f64() - 3.0, 0.0]);
    }
    let path = dir.join("tower.las");
    let cloud = pitsil_io::Cloud::from_positions(pitsil_io::Format::Las, pts);
    let all: Vec<u32> = (0..cloud.len() as u32).collect();
    pitsil_io::write(&path, &cloud, &all, &[], &Default::default()).unwrap();
    path
}

/// Width and height of the box holding the dark pixels of a drawing.
fn ink_extent(png: &Path) -> (u32, u32) {
    let img = pitsil::render::decode_png(&fs::read(png).unwrap()).unwrap();
    let (mut x0, mut x1, mut y0, mut y1) = (u32::MAX, 0, u32::MAX, 0);
    for y in 0..img.height {
        for x in 0..img.width {
            if img.pixel(x, y)[0] < 200 {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
    }
    assert!(x0 <= x1, "nothing drawn in {}", png.display());
    (x1 - x0 + 1, y1 - y0 + 1)
}

#[test]
fn z_up_las_is_drawn_upright_and_up_can_be_overridden() {
    let d = tmp();
    let las = z_up_tower(d.path());
    let info = pitsil(&["info", &s(&las), "--json"]);
    assert_ok(&info);
    let v: serde_json::Value = serde_json::from_str(info.stdout.trim()).unwrap();
    assert_eq!(v["up"], "z");
    let upright = d.path().join("upright.png");
    let r = pitsil(&[
        "reduce",
        &s(&las),
        "--view",
        "30,10",
        "--render",
        &s(&upright),
        "--size",
        "200",
    ]);
    assert_ok(&r);
    assert!(r.stderr.contains("up axis z"), "{}", describe(&r));
    let (w, h) = ink_extent(&upright);
    assert!(2 * h > 3 * w, "a Z-up tower should stand upright: {w} x {h} px");
    let sideways = d.path().join("sideways.png");
    let r = pitsil(&[
        "reduce",
        &s(&las),
        "--view",
        "30,10",
        "--up",
        "y",
        "--render",
        &s(&sideways),
        "--size",
        "200",
    ]);
    assert_ok(&r);
    assert!(!r.stderr.contains("up axis"), "{}", describe(&r));
    let (w2, h2) = ink_extent(&sideways);
    assert!(w2 > h2, "with --up y the tower lies on its side: {w2} x {h2} px");
    // A PLY defaults to +Y.
    let ply = d.path().join("p.ply");
    write_binary_ply(
        &ply,
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    );
    let v: serde_json::Value =
        serde_json::from_str(pitsil(&["info", &s(&ply), "--json"]).stdout.trim()).unwrap();
    assert_eq!(v["up"], "y");
}

#[test]
fn bad_up_axis_and_drawing_extension_are_usage_errors() {
    let d = tmp();
    let out = d.path().join("x.png");
    for bad in ["up", "w", "--x", "zz"] {
        let r = pitsil(&["reduce", &s(&bunny()), "--up", bad, "--render", &s(&out), "-q"]);
        assert_bad(&r, &["--up"]);
    }
    for (args, flag, names) in [
        (
            vec!["reduce", "--render"],
            "--render",
            &["x.jpg", "x.eps", "x"][..],
        ),
        (vec!["render", "-o"], "-o", &["x.jpg", "x.eps", "x"][..]),
        (
            vec!["turntable", "-o"],
            "-o",
            &["x.jpg", "x.pdf", "x.svg", "x"][..],
        ),
    ] {
        for &name in names {
            let p = d.path().join(name);
            let mut a: Vec<String> = vec![args[0].into(), s(&bunny()), args[1].into(), s(&p)];
            a.push("-q".into());
            let r = pitsil(&a);
            assert_bad(&r, &[flag, "use an extension"]);
            assert!(files_in(d.path()).is_empty(), "{name}: {:?}", files_in(d.path()));
        }
    }
    let r = pitsil(&[
        "reduce",
        &s(&bunny()),
        "--render",
        &s(&out),
        "--dot-size",
        "0",
        "-q",
    ]);
    assert_bad(&r, &["--dot-size"]);
}

/// `pitsil reduce` of the bunny from `viewpoint` with `--render out --size size` and `extra`.
fn bunny_drawing(viewpoint: &str, out: &Path, size: &str, extra: &[&str]) -> Run {
    let mut args = vec![
        "reduce".to_string(),
        s(&bunny()),
        format!("--viewpoint={viewpoint}"),
        "--render".into(),
        s(out),
        "--size".into(),
        size.into(),
    ];
    args.extend(extra.iter().map(|x| x.to_string()));
    pitsil(&args)
}

#[test]
fn svg_has_one_circle_per_selected_point_and_level_inks() {
    let d = tmp();
    let svg = d.path().join("bunny.svg");
    let r = bunny_drawing("0,0.1,1", &svg, "300", &["--json", "-q", "--color-by", "level"]);
    assert_ok(&r);
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
    let text = fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<?xml") && text.trim_end().ends_with("</svg>"));
    let circles = text.matches("<circle").count();
    assert_eq!(circles as u64, v["selected"].as_u64().unwrap());
    // Two inks: pits near-black, silhouettes red.
    assert!(text.contains("fill=\"#141414\"") && text.contains("fill=\"#be281e\""));
    // The PNG of the same drawing has ink where the SVG has circles.
    let png = d.path().join("bunny.png");
    let r = bunny_drawing("0,0.1,1", &png, "300", &["-q", "--dot-size", "1"]);
    assert_ok(&r);
    let img = pitsil::render::decode_png(&fs::read(&png).unwrap()).unwrap();
    let first = text.lines().find(|l| l.starts_with("<circle")).unwrap();
    let num = |key: &str| -> f64 {
        let i = first.find(key).unwrap() + key.len() + 2;
        first[i..].split('"').next().unwrap().parse().unwrap()
    };
    let (x, y) = (num("cx") as u32, num("cy") as u32);
    assert!(img.pixel(x, y)[0] < 200, "no ink at the first circle ({x}, {y})");
    // render -o OUT.svg: four panels.
    let panels = d.path().join("panels.svg");
    assert_ok(&pitsil(&[
        "render",
        &s(&bunny()),
        "--viewpoint",
        "0,0.1,1",
        "-o",
        &s(&panels),
        "--size",
        "200",
        "-q",
    ]));
    let text = fs::read_to_string(&panels).unwrap();
    assert_eq!(text.matches("<text").count(), 4);
    assert!(text.contains("width=\"800\""));
}

#[test]
fn points_behind_the_viewer_are_noted() {
    let d = tmp();
    let svg = d.path().join("inside.svg");
    // From inside the bunny's bounding box, part of the selection is behind the eye.
    let r = bunny_drawing("-0.02,0.1,0.0", &svg, "100", &["--json"]);
    assert_ok(&r);
    assert!(
        r.stderr.contains("behind the viewer and not drawn"),
        "{}",
        describe(&r)
    );
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
    let circles = fs::read_to_string(&svg).unwrap().matches("<circle").count() as u64;
    assert!(circles < v["selected"].as_u64().unwrap());
}

/// A PDF file checked for the structure pitsil writes: `%PDF-` header, a classic cross-reference
/// table at `startxref` whose every entry points at its `N 0 obj`, a trailer with `/Size` and
/// `/Root`, `%%EOF`. Returns the text of every object outside streams and the inflated
/// content stream.
fn parse_pdf(bytes: &[u8]) -> (String, String) {
    use std::io::Read;
    assert!(bytes.starts_with(b"%PDF-1."), "no PDF header");
    // ASCII with every other byte as '.', so that string offsets are file offsets.
    let text: String = bytes
        .iter()
        .map(|&b| if b.is_ascii() { b as char } else { '.' })
        .collect();
    assert!(text.trim_end().ends_with("%%EOF"), "no %%EOF");
    let sx = text.rfind("startxref").expect("no startxref");
    let xref: usize = text[sx + 9..].split_whitespace().next().unwrap().parse().unwrap();
    assert!(
        text[xref..].starts_with("xref\n"),
        "startxref does not point at xref"
    );
    let mut lines = text[xref + 5..].lines();
    let head: Vec<usize> = lines
        .next()
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(head[0], 0);
    let size = head[1];
    let table = xref + 5 + text[xref + 5..].find('\n').unwrap() + 1;
    for i in 0..size {
        // Entries are exactly 20 bytes: 10-digit offset, 5-digit generation, n|f, 2-byte EOL.
        let e = &text[table + 20 * i..table + 20 * (i + 1)];
        assert!(e.ends_with("\r\n") || e.ends_with(" \n"), "entry {i}: {e:?}");
        let offset: usize = e[..10].parse().unwrap();
        if &e[17..18] == "n" {
            assert!(
                text[offset..].starts_with(&format!("{i} 0 obj")),
                "xref entry {i} points at {:?}",
                &text[offset..offset + 12]
            );
        }
    }
    let trailer = &text[table + 20 * size..sx];
    assert!(trailer.starts_with("trailer"), "{trailer}");
    assert!(trailer.contains(&format!("/Size {size}")) && trailer.contains("/Root 1 0 R"));
    // The one content stream.
    let f = text.find("/Filter /FlateDecode").expect("no compressed stream");
    let dict_start = text[..f].rfind("obj").unwrap();
    let len: usize = text[dict_start..]
        .split("/Length ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let start = f + text[f..].find("stream\n").unwrap() + 7;
    assert!(
        text[start + len..].starts_with("\nendstream"),
        "/Length {len} is wrong"
    );
    let mut content = String::new();
    flate2::read::ZlibDecoder::new(&bytes[start..start + len])
        .read_to_string(&mut content)
        .unwrap();
    let objects = format!("{}{}", &text[..start], &text[start + len..]);
    (objects, content)
}

/// The dots of a PDF content stream: `x y m x y l S` (a zero-length round-capped line) with
/// its stroke colour `r g b RG` as 8-bit sRGB, in drawing order.
fn pdf_dots(content: &str) -> Vec<([u8; 3], [f64; 2])> {
    let (mut ink, mut args, mut at, mut out) = ([0u8; 3], Vec::<f64>::new(), None, Vec::new());
    for tok in content.split_whitespace() {
        if let Ok(v) = tok.parse::<f64>() {
            args.push(v);
            continue;
        }
        match tok {
            "RG" => ink = [0, 1, 2].map(|k| (args[args.len() - 3 + k] * 255.0).round() as u8),
            "m" => at = Some([args[args.len() - 2], args[args.len() - 1]]),
            "l" => assert_eq!(at, Some([args[args.len() - 2], args[args.len() - 1]])),
            "S" => out.push((ink, at.take().expect("S without a dot"))),
            _ => {}
        }
        args.clear();
    }
    out
}

/// The circles of an SVG drawing with their group's fill, in drawing order.
fn svg_circles(svg: &str) -> Vec<([u8; 3], [f64; 2])> {
    let attr = |line: &str, key: &str| -> String {
        let i = line.find(&format!(" {key}=\"")).unwrap() + key.len() + 3;
        line[i..].split('"').next().unwrap().to_string()
    };
    let mut ink = [0u8; 3];
    let mut out = Vec::new();
    for line in svg.lines() {
        if line.starts_with("<g ") {
            let h = attr(line, "fill");
            ink = [1, 3, 5].map(|k| u8::from_str_radix(&h[k..k + 2], 16).unwrap());
        } else if line.starts_with("<circle") {
            out.push((
                ink,
                [
                    attr(line, "cx").parse().unwrap(),
                    attr(line, "cy").parse().unwrap(),
                ],
            ));
        }
    }
    out
}

/// Asserts that the PDF dots are the SVG circles: same count, inks and centres (to the
/// hundredth both round to).
fn assert_same_dots(pdf: &[([u8; 3], [f64; 2])], svg: &[([u8; 3], [f64; 2])]) {
    assert_eq!(pdf.len(), svg.len());
    for (i, ((ia, a), (ib, b))) in pdf.iter().zip(svg).enumerate() {
        assert_eq!(ia, ib, "dot {i}");
        assert!(
            (a[0] - b[0]).abs() < 0.011 && (a[1] - b[1]).abs() < 0.011,
            "dot {i}: {a:?} vs {b:?}"
        );
    }
}

#[test]
fn pdf_draws_the_svg_circles_in_the_level_inks() {
    let d = tmp();
    let (pdf, svg) = (d.path().join("bunny.pdf"), d.path().join("bunny.svg"));
    // From outside (every selected point drawn) and from inside the bunny's bounding box (part
    // of the selection behind the eye: not drawn, and said so).
    for (viewpoint, inside) in [("0,0.1,1", false), ("-0.02,0.1,0.0", true)] {
        let extra = ["--json", "--color-by", "level", "--dot-size", "1.25"];
        let r = bunny_drawing(viewpoint, &pdf, "300", &extra);
        assert_ok(&r);
        assert_eq!(
            r.stderr.contains("behind the viewer and not drawn"),
            inside,
            "{}",
            describe(&r)
        );
        let selected = serde_json::from_str::<serde_json::Value>(r.stdout.trim()).unwrap()["selected"]
            .as_u64()
            .unwrap() as usize;
        assert_ok(&bunny_drawing(viewpoint, &svg, "300", &extra));
        let (objects, content) = parse_pdf(&fs::read(&pdf).unwrap());
        assert!(objects.contains("/MediaBox [0 0 300 300]"), "{objects}");
        assert!(objects.contains("/CA 0.85"), "{objects}");
        assert!(content.contains("\n1 J\n2.5 w\n"), "round caps, the dot diameter");
        let dots = pdf_dots(&content);
        assert_same_dots(&dots, &svg_circles(&fs::read_to_string(&svg).unwrap()));
        if inside {
            assert!(
                dots.len() < selected && !dots.is_empty(),
                "{} of {selected}",
                dots.len()
            );
        } else {
            assert_eq!(dots.len(), selected);
        }
        // Pits near-black, silhouettes brick red.
        for ink in [[20, 20, 20], [190, 40, 30]] {
            assert!(dots.iter().any(|(i, _)| *i == ink), "no dot in {ink:?}");
        }
    }
    // render -o OUT.pdf: the four captioned panels of the SVG.
    let (pdf, svg) = (d.path().join("panels.pdf"), d.path().join("panels.svg"));
    for out in [&pdf, &svg] {
        let args = [
            "render",
            &s(&bunny()),
            "--viewpoint",
            "0,0.1,1",
            "-o",
            &s(out),
            "--size",
            "200",
            "-q",
        ];
        assert_ok(&pitsil(&args));
    }
    let (objects, content) = parse_pdf(&fs::read(&pdf).unwrap());
    let svg = fs::read_to_string(&svg).unwrap();
    let height = svg.split("height=\"").nth(1).unwrap().split('"').next().unwrap();
    assert!(
        objects.contains(&format!("/MediaBox [0 0 800 {height}]")),
        "{objects}"
    );
    assert!(objects.contains("/BaseFont /Helvetica"), "{objects}");
    assert_eq!(content.matches(" Tj").count(), 4);
    assert!(content.contains("(input: 35,947 points) Tj"), "{content}");
    assert_same_dots(&pdf_dots(&content), &svg_circles(&svg));
}

#[test]
fn pdf_output_errors_leave_no_file() {
    let d = tmp();
    let missing = d.path().join("no_such_folder").join("x.pdf");
    let r = bunny_drawing("0,0.1,1", &missing, "100", &["-q"]);
    assert_bad(&r, &["x.pdf", "does not exist"]);
    let folder = d.path().join("folder.pdf");
    fs::create_dir(&folder).unwrap();
    let r = bunny_drawing("0,0.1,1", &folder, "100", &["-q"]);
    assert_bad(&r, &["folder.pdf", "is a directory"]);
    // A bad input found after the output was checked: no PDF and no temporary file.
    let broken = d.path().join("broken.ply");
    fs::write(
        &broken,
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n",
    )
    .unwrap();
    let out = d.path().join("out.pdf");
    let r = pitsil(&["reduce", &s(&broken), "--render", &s(&out), "-q"]);
    assert_bad(&r, &["broken.ply"]);
    assert_eq!(files_in(d.path()), ["broken.ply", "folder.pdf"]);
}

/// The chunks of a PNG file, in order: type and data.
fn png_chunks(bytes: &[u8]) -> Vec<([u8; 4], &[u8])> {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let mut out = Vec::new();
    let mut i = 8;
    while i + 12 <= bytes.len() {
        let len = u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
        out.push((
            bytes[i + 4..i + 8].try_into().unwrap(),
            &bytes[i + 8..i + 8 + len],
        ));
        i += 12 + len;
    }
    out
}

#[test]
fn turntable_frames_are_the_reductions_of_their_viewpoints() {
    let d = tmp();
    let out = d.path().join("spin.png");
    let frames = 4;
    // The turntable of this test, written to `out`.
    let spin = |out: &Path| -> Vec<String> {
        let args = [
            "--frames",
            "4",
            "--elevation",
            "15",
            "--size",
            "96",
            "--seed",
            "3",
            "-q",
        ];
        ["turntable".into(), s(&bunny()), "-o".into(), s(out)]
            .into_iter()
            .chain(args.map(String::from))
            .collect()
    };
    let mut with_json = spin(&out);
    with_json.push("--json".into());
    let r = pitsil(&with_json);
    assert_ok(&r);
    let bytes = fs::read(&out).unwrap();
    let chunks = png_chunks(&bytes);
    let actl = chunks
        .iter()
        .find(|(t, _)| t == b"acTL")
        .expect("no acTL chunk")
        .1;
    assert_eq!(u32::from_be_bytes(actl[..4].try_into().unwrap()), frames);
    assert_eq!(
        chunks.iter().filter(|(t, _)| t == b"fcTL").count(),
        frames as usize
    );
    let images = pitsil::render::decode_apng_frames(&bytes).unwrap();
    assert_eq!(images.len(), frames as usize);
    let v: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
    let list = v["frames"].as_array().unwrap();
    assert_eq!(list.len(), frames as usize);
    for (k, f) in list.iter().enumerate() {
        assert_eq!(f["azimuth"].as_f64().unwrap(), 90.0 * k as f64);
        assert_eq!(f["elevation"].as_f64().unwrap(), 15.0);
        let vp: Vec<String> = f["viewpoint"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap().to_string())
            .collect();
        let vp = vp.join(",");
        let png = d.path().join(format!("frame{k}.png"));
        let r = pitsil(&[
            "reduce",
            &s(&bunny()),
            &format!("--viewpoint={vp}"),
            "--seed",
            "3",
            "--json",
            "-q",
            "--render",
            &s(&png),
            "--size",
            "96",
        ]);
        assert_ok(&r);
        let want: serde_json::Value = serde_json::from_str(r.stdout.trim()).unwrap();
        assert_eq!(f["selected"], want["selected"], "frame {k}");
        let img = pitsil::render::decode_png(&fs::read(&png).unwrap()).unwrap();
        assert!(
            img == images[k],
            "frame {k} differs from reduce --viewpoint {vp} --render"
        );
    }
    // The same bytes on one thread.
    let one = d.path().join("one.png");
    let r = pitsil_env(&spin(&one), "RAYON_NUM_THREADS", "1");
    assert_ok(&r);
    assert_eq!(fs::read(&one).unwrap(), bytes);
}
