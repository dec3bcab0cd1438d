//! Regression tests for the findings of the fuzz targets in `fuzz/` (the table in
//! `FUZZING.md`), each with its input as fixed data; all findings are fixed and every test
//! runs. The reader findings whose failure was an absurd allocation request (6, 7 and 12) are
//! in `reader_allocations.rs`, whose allocator measures them. `fuzz_seeds_never_panic` replays
//! every seed file of the fuzz corpora.

use pitsil_core::inversion::{invert_point, Inversion};
use pitsil_core::validate::{check_hull, is_extreme_brute_force};
use pitsil_core::{hpr, ConvexHull, DVec3};
use pitsil_io::{Format, ReadOptions};
use std::path::Path;

/// `2^e` exactly, for `e` in -1074..=1023.
fn pow2(e: i32) -> f64 {
    let mut s = 1.0;
    let step = if e >= 0 { 2.0 } else { 0.5 };
    for _ in 0..e.unsigned_abs() {
        s *= step;
    }
    s
}

fn lattice(coords: &[[i32; 3]]) -> Vec<DVec3> {
    coords
        .iter()
        .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
        .collect()
}

/// The brute-force vertex set of a small set.
fn brute(points: &[DVec3]) -> Vec<u32> {
    (0..points.len())
        .filter(|&i| is_extreme_brute_force(points, i))
        .map(|i| i as u32)
        .collect()
}

/// Finding 1 (`fuzz/hull`, input `000a0b7e000000 8979 85fe f804 2792 bcfe 5425 c15a 336b 0ae8
/// 9856 2c83 6f92 1445 c16b f63b`): ten lattice points and four copies of the origin, scaled by
/// 2^1008 (exactly). Unscaled, `robust::orient3d` overflows to inf/NaN on coordinates this large
/// (and a NaN determinant would read as coplanar); the hull prescales such sets by an exact power
/// of two, so the hull must be that of the unscaled set, for huge and for tiny coordinates.
const HUGE_SET: [[i32; 3]; 14] = [
    [-119, 121, -123],
    [-2, -8, 4],
    [39, -110, -68],
    [-2, 84, 37],
    [-63, 90, 51],
    [107, 10, -24],
    [-104, 86, 44],
    [-125, 111, -110],
    [20, 69, -63],
    [107, -10, 59],
    [0, 0, 0],
    [0, 0, 0],
    [0, 0, 0],
    [0, 0, 0],
];

#[test]
fn hull_huge_coordinates_reference_is_sound() {
    // The unscaled set is an ordinary hull: the scaling tests below compare against it.
    let small = lattice(&HUGE_SET);
    let h = ConvexHull::new(&small).unwrap();
    check_hull(&small, &h).unwrap();
    assert_eq!(h.vertices, brute(&small));
}

#[test]
fn hull_huge_coordinates_power_of_two_scaling() {
    let small = lattice(&HUGE_SET);
    let expect = ConvexHull::new(&small).unwrap().vertices;
    for e in [340, 700, 1008] {
        let s = pow2(e);
        let big: Vec<DVec3> = small.iter().map(|&p| p * s).collect();
        let h = ConvexHull::new(&big)
            .unwrap_or_else(|err| panic!("scale 2^{e}: {err} (the set is not coplanar)"));
        assert_eq!(h.vertices, expect, "scale 2^{e}");
    }
}

#[test]
fn hull_tiny_coordinates_power_of_two_scaling() {
    let small = lattice(&HUGE_SET);
    let expect = ConvexHull::new(&small).unwrap().vertices;
    for e in [-340, -700, -1000] {
        let s = pow2(e);
        let tiny: Vec<DVec3> = small.iter().map(|&p| p * s).collect();
        assert!(
            tiny.iter().zip(&small).all(|(t, p)| *t * pow2(-e) == *p),
            "inexact scaling"
        );
        let h = ConvexHull::new(&tiny)
            .unwrap_or_else(|err| panic!("scale 2^{e}: {err} (the set is not coplanar)"));
        assert_eq!(h.vertices, expect, "scale 2^{e}");
    }
}

/// Finding 2 (`fuzz/operators`, artifact `crash-9a55d41d7ec7603eedd26ec242c646855e5833f5`:
/// spherical flipping, R = 10, of points of size ~2.7e303, whose images are as large): the same
/// overflow through `hpr`. Scaling the scene and the radius by 2^k about the viewpoint scales
/// every image by 2^k exactly, so the visible set must not change.
#[test]
fn hpr_huge_coordinates_power_of_two_scaling() {
    let small = lattice(&HUGE_SET[..10]);
    let expect = hpr(&small, DVec3::ZERO, Inversion::SphericalFlip { radius: 256.0 }).unwrap();
    assert!(!expect.is_empty());
    for e in [300, 1000] {
        let s = pow2(e);
        let big: Vec<DVec3> = small.iter().map(|&p| p * s).collect();
        let inv = Inversion::SphericalFlip { radius: 256.0 * s };
        // The images really are the scaled images of the small scene.
        for (p, q) in small.iter().zip(&big) {
            let (a, b) = (
                invert_point(*p, DVec3::ZERO, Inversion::SphericalFlip { radius: 256.0 }),
                invert_point(*q, DVec3::ZERO, inv),
            );
            assert_eq!(a * s, b, "image scaling is not exact at 2^{e}");
        }
        let got = hpr(&big, DVec3::ZERO, inv).unwrap_or_else(|err| panic!("scale 2^{e}: {err}"));
        assert_eq!(got, expect, "scale 2^{e}");
    }
}

/// Finding 3 (`fuzz/hull`, artifact `crash-beb459bb61fe72fea42052d580b6c49e3335eae5`): subnormal
/// and huge coordinates (1.5e-323 … 1.1e74) mixed with small lattice points, too wide a range
/// for any exact prescaling: the predicates would underflow and give inconsistent signs (the
/// hull once failed with `Internal("horizon is not a simple cycle")`). The answer is
/// `HullError::OutOfRange` with the smallest nonzero and the largest magnitude.
#[test]
fn hull_subnormal_coordinates_internal_error() {
    let pts = [
        DVec3::new(5.432309223626e-312, -1.0, -1.0),
        DVec3::new(8.46509716041852e-308, 0.0, -1.0),
        DVec3::new(-1.0, -1.0, 1.1063927031522029e74),
        DVec3::new(-1.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 0.9999999999999999),
        DVec3::new(0.0, 0.0, -1.5e-323),
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, 3.310369715525099e-28, 1.0),
        DVec3::new(0.0, 0.0, 0.0),
    ];
    match ConvexHull::new(&pts) {
        Err(pitsil_core::HullError::OutOfRange { min, max }) => {
            assert_eq!((min, max), (1.5e-323, 1.1063927031522029e74));
        }
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

/// Finding 4 (`fuzz/hull`, artifact `crash-f01e4940dc7c1e514d95fe7eba059c44584c30c3`, input
/// `0201955bab000200010203820302ffffffffffffffffffffff75d0dec0172dfc03a36a949a5b0e73f193cab5d027
/// 56000102380102020202`): five finite points whose coordinates range from 1.3e-212 to 1.4e290,
/// too wide for the power-of-two prescaling. NaN distances once left a quickhull face with
/// points but no apex, and the insertion panicked (index out of bounds). The answer is
/// `HullError::OutOfRange`, without a panic.
#[test]
fn hull_wide_dynamic_range_index_out_of_bounds() {
    let pts = [
        DVec3::new(-1.4175917101810074e290, -2.4758800785707605e27, 70368744177664.0),
        DVec3::new(-2990671627550720.0, -4.951760157141521e27, -4.951760157141451e27),
        DVec3::new(-2990671627550720.5, -4.951760157141521e27, -4.951760157141451e27),
        DVec3::new(
            -1.2958194961337075e-212,
            -4.951760157141521e27,
            -4.951760157141451e27,
        ),
        DVec3::new(2.47588007856777e27, -4.951760157141521e27, 2.4758800785708315e27),
    ];
    let r = std::panic::catch_unwind(|| ConvexHull::new(&pts));
    match r {
        Err(_) => panic!("ConvexHull::new panicked"),
        Ok(Err(pitsil_core::HullError::OutOfRange { min, max })) => {
            assert_eq!((min, max), (1.2958194961337075e-212, 1.4175917101810074e290));
        }
        Ok(other) => panic!("expected OutOfRange, got {other:?}"),
    }
}

/// Finding 9 (`fuzz/hull`, artifact `crash-30bf620e528791a33c8fbe697ca1528a8f648a7c`): a cluster
/// of points near 10878 (differences down to 1.8e-12) plus one point at x = 1.19e103. The hull
/// prescales this set; had it brought the largest coordinate near 1, the cluster's differences
/// would be ~1e-115 and products of three of them (~1e-345) would underflow, missing vertex 0.
/// It brings the largest coordinate to about 2^300 instead, which leaves room for the small
/// differences. The exact answer (brute force in rational arithmetic, and the hull of the same
/// set scaled by 2^-242) is [0, 2, 3, 7, 11, 14].
#[test]
fn hull_prescaling_underflows_small_differences() {
    let pts = [
        DVec3::new(10877.999999999998, 10878.0, 10878.0),
        DVec3::new(10878.0, 10878.0, 10878.0),
        DVec3::new(10877.999999999998, 10877.999999999998, 10878.0),
        DVec3::new(1.1944584885748615e103, 10878.0, 10878.0),
        DVec3::new(10878.0, 10878.0, 10878.0),
        DVec3::new(10878.0, 10878.0, 10878.0),
        DVec3::new(10878.0, 10878.0, 10878.0),
        DVec3::new(10878.0, 10879.0, 10878.0),
        DVec3::new(10878.000000000002, 10878.0, 10878.0),
        DVec3::new(10878.0, 10878.0, 10878.0),
        DVec3::new(10878.0, 10878.0, 10878.0),
        DVec3::new(10880.000000000002, 10878.0, 10881.0),
        DVec3::new(10879.0, 10878.0, 10878.0),
        DVec3::new(10878.0, 10878.0, 10878.0),
        DVec3::new(10878.0, 10881.0, 10881.0),
    ];
    let exact = vec![0, 2, 3, 7, 11, 14];
    // The same set scaled by 2^-242 (exact) stays away from overflow and underflow.
    let scaled: Vec<DVec3> = pts.iter().map(|&p| p * pow2(-242)).collect();
    assert!(scaled.iter().zip(&pts).all(|(s, p)| *s * pow2(242) == *p));
    assert_eq!(
        ConvexHull::new(&scaled).unwrap().vertices,
        exact,
        "scaled reference"
    );
    assert_eq!(ConvexHull::new(&pts).unwrap().vertices, exact);
}

/// Finding 10 (`fuzz/operators`, artifact `crash-4c8815af642ec687cbf80b52f3456c33b832a30a`): HPR
/// with spherical flipping (R = 10) from (0, 100, 0) of four points, one of them at
/// y = 1.19e103. The images range from 1.1e-73 to 1.7e30, and an unscaled hull of them missed
/// vertex 1. The exact answer (rational brute force on the images; also
/// `is_extreme_brute_force`) is [0, 1, 2, 3] for `hpr`, and the hull of the images with the
/// viewpoint has all five points as vertices.
#[test]
fn hpr_images_of_mixed_magnitude_miss_a_vertex() {
    let pts = [
        DVec3::new(-1.0, -1.0, -1.0),
        DVec3::new(-1.0, -1.0, 0.0),
        DVec3::new(0.0, 1.1945440842213002e103, -1.0),
        DVec3::new(-1.0, -1.0, 1.0),
    ];
    let c = DVec3::new(0.0, 100.0, 0.0);
    let inv = Inversion::SphericalFlip { radius: 10.0 };
    let imgs: Vec<DVec3> = pts
        .iter()
        .map(|&p| invert_point(p, c, inv))
        .chain([DVec3::ZERO])
        .collect();
    assert_eq!(brute(&imgs), vec![0, 1, 2, 3, 4], "reference");
    assert_eq!(
        ConvexHull::new(&imgs).unwrap().vertices,
        vec![0, 1, 2, 3, 4],
        "hull of the images"
    );
    assert_eq!(hpr(&pts, c, inv).unwrap(), vec![0, 1, 2, 3]);
}

/// A PLY header whose element count has more digits than `u64` holds.
const PLY_HUGE_COUNT: &[u8] = b"ply\nformat ascii 1.0\nelement vertex 99999999999999999999\n\
property float x\nproperty float y\nproperty float z\nend_header\n";

/// Same, in the version number of the format line.
const PLY_HUGE_VERSION: &[u8] = b"ply\nformat binary_little_endian 99999999999999999999.0\n\
element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";

/// Finding 5 (`fuzz/read_ply`, artifact `crash-7ff0fa4766c3e9b9a5617ca25601fde23971c8b6`,
/// minimized by hand): ply-rs 0.1.3 panics in `ply_grammar.rs:23` (`n.parse().unwrap()`,
/// `ParseIntError { kind: PosOverflow }`) inside `Parser::read_header` on such numbers.
/// pitsil-io's `precheck_header` rejects them before ply-rs sees the header: reading them in
/// memory and from a file must be an error, not a panic.
#[test]
fn ply_header_number_overflow_in_memory() {
    for bytes in [PLY_HUGE_COUNT, PLY_HUGE_VERSION] {
        let r = std::panic::catch_unwind(|| {
            pitsil_io::read_bytes(Path::new("x.ply"), bytes, Format::Ply, &ReadOptions::default())
                .map(|c| c.positions.len())
        });
        let r = r.unwrap_or_else(|_| panic!("read_bytes panicked on {:?}", String::from_utf8_lossy(bytes)));
        assert!(r.is_err(), "{r:?}");
    }
}

#[test]
fn ply_header_number_overflow_from_file() {
    let dir = std::env::temp_dir().join(format!("pitsil-fuzz-regr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (k, bytes) in [PLY_HUGE_COUNT, PLY_HUGE_VERSION].into_iter().enumerate() {
        let path = dir.join(format!("huge{k}.ply"));
        std::fs::write(&path, bytes).unwrap();
        let r = std::panic::catch_unwind(|| {
            pitsil_io::read(&path, &ReadOptions::default()).map(|c| c.positions.len())
        });
        let _ = std::fs::remove_file(&path);
        let r = r.unwrap_or_else(|_| panic!("read panicked on {:?}", String::from_utf8_lossy(bytes)));
        assert!(r.is_err(), "{r:?}");
    }
    let _ = std::fs::remove_dir(&dir);
}

/// Finding 11 (`fuzz/read_ply`, artifact `crash-27625ab58111177ec6f86b2056e67c686dbc56e3`,
/// `format ascii 0.000000500000000000000000000000000000000rojert+ as`): ply-rs's grammar parses
/// the longest digit run where a number starts and unwraps the `u64` parse before it looks at
/// what follows, so a digit run beyond `u64` followed by other characters panics in ply-rs.
/// pitsil-io's header check looks at the leading digit run of every `.`-part of every
/// `format`/`element` token: each input must be rejected by that check ("out of range"), not
/// reach ply-rs (whose panics pitsil-io also catches, with a different error).
#[test]
fn ply_header_number_overflow_before_other_characters() {
    let inputs: [&[u8]; 3] = [
        // The artifact's first two lines (its minor version: 39 digits, then letters).
        b"ply \nformat ascii 0.000000500000000000000000000000000000000rojert+ as \n",
        b"ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999999999x\n\
          property float x\nproperty float y\nproperty float z\nend_header\n",
        b"ply\nformat ascii 99999999999999999999a.0\nelement vertex 1\nend_header\n",
    ];
    let dir = std::env::temp_dir().join(format!("pitsil-fuzz-regr-digits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (k, bytes) in inputs.into_iter().enumerate() {
        let shown = String::from_utf8_lossy(bytes);
        let mem = pitsil_io::read_bytes(Path::new("x.ply"), bytes, Format::Ply, &ReadOptions::default());
        let e = mem.map(|c| c.positions.len()).expect_err(&shown).to_string();
        assert!(e.contains("out of range"), "in memory, {shown:?}: {e}");
        let path = dir.join(format!("digits{k}.ply"));
        std::fs::write(&path, bytes).unwrap();
        let disk = pitsil_io::read(&path, &ReadOptions::default());
        let _ = std::fs::remove_file(&path);
        let e = disk.map(|c| c.positions.len()).expect_err(&shown).to_string();
        assert!(e.contains("out of range"), "from a file, {shown:?}: {e}");
    }
    let _ = std::fs::remove_dir(&dir);
}

/// A header longer than the first MiB of a stream, which `read_ply_stream` checks, with an
/// element count beyond `u64` after it: the ply-rs panic is caught (`guarded`) and is an error.
#[test]
fn ply_header_number_overflow_after_a_long_header() {
    let mut bytes = b"ply\nformat binary_little_endian 1.0\n".to_vec();
    while bytes.len() < (1 << 20) + 100 {
        bytes.extend_from_slice(b"comment padding padding padding padding padding padding\n");
    }
    bytes.extend_from_slice(
        b"element vertex 99999999999999999999\nproperty float x\nproperty float y\n\
        property float z\nend_header\n",
    );
    let mem = pitsil_io::read_bytes(Path::new("x.ply"), &bytes, Format::Ply, &ReadOptions::default());
    assert!(mem.is_err(), "in memory: {:?}", mem.map(|c| c.positions.len()));
    let path = std::env::temp_dir().join(format!("pitsil-fuzz-regr-long-{}.ply", std::process::id()));
    std::fs::write(&path, &bytes).unwrap();
    let disk = std::panic::catch_unwind(|| {
        pitsil_io::read(&path, &ReadOptions::default()).map(|c| c.positions.len())
    });
    let _ = std::fs::remove_file(&path);
    let disk = disk.unwrap_or_else(|_| panic!("read panicked"));
    assert!(disk.is_err(), "from a file: {disk:?}");
}

/// Finding 8 (`fuzz/operators`, artifact `crash-ec0c7b775a97616cfc62ee4a22b30d7530383106`): TPO
/// (γ = 0.5) about the origin of (0, 0, −5e-324) and three origins. Scaling a subnormal vector
/// by `2^-e` in one step (`e = floor(log2 m) <= -1024`) gives an infinite factor, a NaN norm and
/// a NaN image, which `tpo` reported as `Hull(NonFinite { index: 0 })` for finite input;
/// `inversion::robust_norm` scales in two steps, so the norms of subnormal vectors are exact.
#[test]
fn robust_norm_of_subnormal_vector_is_finite() {
    use pitsil_core::inversion::robust_norm;
    use pitsil_core::{tpo, HullError, OperatorError};
    let tiny = f64::from_bits(1); // 5e-324
    assert_eq!(robust_norm(DVec3::new(0.0, 0.0, -tiny)), tiny);
    assert_eq!(robust_norm(DVec3::new(3.0 * tiny, 4.0 * tiny, 0.0)), 5.0 * tiny);
    let pts = [DVec3::new(0.0, 0.0, -tiny), DVec3::ZERO, DVec3::ZERO, DVec3::ZERO];
    let img = invert_point(pts[0], DVec3::ZERO, Inversion::Exponential { gamma: 0.5 });
    assert!(img.is_finite(), "image {img:?}");
    let r = tpo(&pts, DVec3::ZERO, 0.5);
    assert!(
        !matches!(r, Err(OperatorError::Hull(HullError::NonFinite { .. }))),
        "{r:?} for finite input"
    );
}

/// Every seed of the reader targets' corpora (`fuzz/seeds/<target>/`, each folder present) goes
/// through the readers without a panic, with the format its target uses.
#[test]
fn fuzz_seeds_never_panic() {
    let seeds = pitsil_tests::repo_root().join("fuzz/seeds");
    let targets: [(&str, &[Format]); 8] = [
        ("read_ply", &[Format::Ply]),
        ("read_pcd", &[Format::Pcd]),
        ("read_text", &[Format::Xyz, Format::Pts]),
        ("read_obj_off", &[Format::Obj, Format::Off]),
        ("read_ptx", &[Format::Ptx]),
        ("read_bin", &[Format::Bin]),
        ("read_las", &[Format::Las]),
        ("read_e57", &[Format::E57]),
    ];
    let mut n = 0;
    for (target, formats) in targets {
        let dir = std::fs::read_dir(seeds.join(target))
            .unwrap_or_else(|e| panic!("{}: {e}", seeds.join(target).display()));
        for entry in dir {
            let path = entry.unwrap().path();
            let bytes = std::fs::read(&path).unwrap();
            for &f in formats {
                let (bytes, opts) = if f == Format::Bin {
                    // The read_bin target takes the column count from the first byte.
                    let cols = bytes[0] % 17;
                    let opts = ReadOptions {
                        bin_columns: (cols != 0).then_some(cols as usize),
                        ..Default::default()
                    };
                    (&bytes[1..], opts)
                } else {
                    (&bytes[..], ReadOptions::default())
                };
                let _ = pitsil_io::read_bytes(Path::new("seed"), bytes, f, &opts);
                n += 1;
            }
        }
    }
    assert!(n > 0, "no seeds found in {}", seeds.display());
}

/// Finding 13 (`fuzz/hull`, artifact `crash-ada701e798024e9e7cbde5585be788339d5fef27`):
/// subnormal coordinates (5e-324, 1.65e-309) beside coordinates near 2^31. Products of three
/// small differences (and the tails of their exact expansions) would underflow and the
/// predicates lose exactness (the incremental walk once failed with `Internal("horizon is not a
/// simple cycle")`). Magnitudes more than 2^500 apart give `HullError::OutOfRange` before any
/// predicate runs, in both constructions.
#[test]
fn hull_subnormal_beside_large_coordinates_is_out_of_range() {
    use pitsil_core::hull::{Algorithm, HullBuilder};
    let pts = [
        DVec3::new(-5e-324, 0.0, 0.0),
        DVec3::new(-16777216.0, -16777216.0, 0.0),
        DVec3::new(0.0, -0.0, 0.0),
        DVec3::new(-50331648.0, -117440512.0, 1929379840.0),
        DVec3::new(1.650069791769675e-309, 67108864.0, 1795162112.0),
        DVec3::new(0.0, 1.1546204786843024e-189, 0.0),
        DVec3::new(4.95075974e-315, 0.0, 0.0),
        DVec3::new(352321536.0, -645922816.0, 16777216.0),
        DVec3::new(0.0, -5e-324, 0.0),
        DVec3::new(16777216.0, -830472192.0, 889192448.0),
        DVec3::new(0.0, -1728053248.0, -16777216.0),
        DVec3::new(704643072.0, -1291845632.0, 33554432.0),
    ];
    for algorithm in [Algorithm::Incremental, Algorithm::Quickhull] {
        match HullBuilder::new().algorithm(algorithm).build(&pts, true) {
            Err(pitsil_core::HullError::OutOfRange { min, max }) => {
                assert_eq!(min, 5e-324);
                assert_eq!(max, 1929379840.0);
            }
            other => panic!("{algorithm:?}: {other:?}"),
        }
    }
    // Without the tiny coordinates the set is in range and exact.
    let ok: Vec<DVec3> = pts
        .iter()
        .copied()
        .filter(|p| p.to_array().iter().all(|c| *c == 0.0 || c.abs() >= 1.0))
        .collect();
    let h = ConvexHull::new(&ok).unwrap();
    pitsil_core::validate::check_hull(&ok, &h).unwrap();
}

/// Finding 14 (`fuzz/operators`, artifact `crash-781998d782b1337506b5e09a0128913af8ad78eb`): HPR
/// with γ = −2 of a finite point 6.7e-250 from the viewpoint maps it to r^γ ≈ 2e498, which
/// overflows. The error must name the cause, `OperatorError::ImageOutOfRange { index: 3 }`, not
/// blame the finite input point as non-finite.
#[test]
fn hpr_image_overflow_is_named() {
    use pitsil_core::{hpr, Inversion, OperatorError};
    let pts = [
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(7.642757493177862e-41, 1.0, -1.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(3.1399228876330755e-294, 6.71666879393262e-250, 0.0),
    ];
    let r = hpr(&pts, DVec3::ZERO, Inversion::Exponential { gamma: -2.0 });
    assert_eq!(r, Err(OperatorError::ImageOutOfRange { index: 3 }));
    assert!(r.unwrap_err().to_string().contains("point 3"));
}

/// Finding 15 (`fuzz/operators`, artifact `crash-c1ae856822a68c03d7ecf09f98a197fb393d5751`): HPR
/// (γ = −0.5, viewpoint (0, 18, 0)) of points from 4e12 to 6e206 away: the images run from 2^101
/// down to 2^-222. Unscaled, coordinates below 2^-200 beside large ones make the predicates
/// inexact (both constructions gave a hull with a reflex edge and two extra vertices), so the
/// hull prescales sets whose smallest nonzero coordinate is below 2^-200. The answer must be
/// that of the images scaled by 2^200 (validated, brute force), in both constructions.
#[test]
fn hpr_images_with_tiny_beside_large_coordinates_are_prescaled() {
    use pitsil_core::hull::{Algorithm, HullBuilder};
    use pitsil_core::inversion::{invert_point, Inversion};
    use pitsil_core::validate::{check_hull, is_extreme_brute_force};
    let pts = [
        DVec3::new(373833953443840.0, -4398046511104.0, 0.0),
        DVec3::new(373833953443840.0, -4398046511104.0, 0.0),
        DVec3::new(
            5.5181021611244305e205,
            -5.016456510113119e204,
            1.0032913020226237e205,
        ),
        DVec3::new(
            -6.0699123772368736e206,
            -6.0699123772368736e206,
            -6.0699123772368736e206,
        ),
        DVec3::new(
            -6.0699123772368736e206,
            -6.0699123772368736e206,
            -6.0699123772368736e206,
        ),
        DVec3::new(
            2.95970934096674e206,
            -5.969583247034611e206,
            5.969583247034611e206,
        ),
        DVec3::new(
            5.5181021611244305e206,
            4.765633684607463e206,
            -5.166950205416512e206,
        ),
        DVec3::new(
            -5.016456510113119e204,
            -5.016456510113119e204,
            -5.016456510113119e204,
        ),
        DVec3::new(
            -5.016456510113119e204,
            -1.655430648337329e206,
            -5.016456510113119e204,
        ),
        DVec3::new(
            -5.016456510113119e204,
            -5.016456510113119e204,
            -5.01645651011312e204,
        ),
        DVec3::new(
            4.013165208090495e205,
            -2.6085573852588217e206,
            -4.815798249708596e206,
        ),
        DVec3::new(
            2.658721950359953e206,
            -3.762342382584839e206,
            6.270570637641398e206,
        ),
    ];
    let c = DVec3::new(0.0, 18.0, 0.0);
    let inv = Inversion::Exponential { gamma: -0.5 };
    let mut imgs: Vec<DVec3> = pts.iter().map(|&p| invert_point(p, c, inv)).collect();
    imgs.push(DVec3::ZERO);
    let scaled: Vec<DVec3> = imgs.iter().map(|&p| p * 2f64.powi(200)).collect();
    let expect: Vec<u32> = (0..scaled.len())
        .filter(|&i| is_extreme_brute_force(&scaled, i))
        .map(|i| i as u32)
        .collect();
    assert_eq!(expect, vec![0, 1, 2, 6, 7, 8, 9, 11, 12]);
    for algorithm in [Algorithm::Incremental, Algorithm::Quickhull] {
        let h = HullBuilder::new()
            .algorithm(algorithm)
            .build(&imgs, true)
            .unwrap();
        check_hull(&scaled, &h).unwrap_or_else(|e| panic!("{algorithm:?}: {e}"));
        assert_eq!(h.vertices, expect, "{algorithm:?}");
    }
    let v = pitsil_core::hpr(&pts, c, inv).unwrap();
    assert_eq!(v, vec![0, 1, 2, 6, 7, 8, 9, 11]);
}
