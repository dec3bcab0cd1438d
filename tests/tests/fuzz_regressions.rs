//! Regression tests for the findings of the fuzz targets in `fuzz/` (see `FUZZING.md`).
//!
//! Each test holds its input as fixed data. Tests of bugs that are not fixed yet are
//! `#[ignore = "bug: ..."]`: run them with `cargo test -p pitsil-tests --test fuzz_regressions --
//! --ignored --skip laz --skip evlr`, and those two alone (while open they abort the test binary
//! on a failed allocation). The last test replays every seed file of the fuzz corpora.

use pitsil_core::inversion::{invert_point, Inversion};
use pitsil_core::validate::{check_hull, is_extreme_brute_force};
use pitsil_core::{hpr, ConvexHull, DVec3};
use pitsil_io::{Format, ReadOptions};
use std::path::Path;

/// Records the largest single allocation request of this test binary, so tests can check that
/// no header count makes a reader reserve absurd amounts (with overcommit the reservation itself
/// succeeds, but it aborts where memory is limited: `ulimit -v`, wasm32, containers).
#[allow(unsafe_code)]
mod alloc_probe {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::sync::atomic::{AtomicUsize, Ordering};

    pub static LARGEST: AtomicUsize = AtomicUsize::new(0);

    pub struct Probe;

    // SAFETY: every call is forwarded unchanged to the system allocator.
    unsafe impl GlobalAlloc for Probe {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
            System.alloc(layout)
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            System.dealloc(ptr, layout)
        }
        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
            System.alloc_zeroed(layout)
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            LARGEST.fetch_max(new_size, Ordering::Relaxed);
            System.realloc(ptr, layout, new_size)
        }
    }

    #[global_allocator]
    static GLOBAL: Probe = Probe;
}

/// Largest single allocation request so far in this test binary.
fn largest_allocation() -> usize {
    alloc_probe::LARGEST.load(std::sync::atomic::Ordering::Relaxed)
}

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

/// Found by `fuzz/hull` (input `000a0b7e000000 8979 85fe f804 2792 bcfe 5425 c15a 336b 0ae8
/// 9856 2c83 6f92 1445 c16b f63b`): ten lattice points and four copies of the origin, scaled by
/// 2^1008 (exactly). The hull must be that of the unscaled set; `ConvexHull::new` said
/// `Coplanar`, because `robust::orient3d` overflowed to inf/NaN on coordinates this large and
/// `predicates::above` maps a NaN determinant to `Ordering::Equal`. Fixed in 094aa06 (exact
/// power-of-two prescaling in `HullBuilder::build`); these tests keep it fixed, for tiny
/// coordinates too.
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

/// Found by `fuzz/operators` (artifact `crash-9a55d41d7ec7603eedd26ec242c646855e5833f5`:
/// spherical flipping, R = 10, of points of size ~2.7e303, whose images are as large): the hull
/// of the images overflowed the predicates as above (fixed by the same prescaling). Scaling the scene and the radius by 2^k
/// about the viewpoint scales every image by 2^k exactly, so the visible set must not change.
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

/// Found by `fuzz/hull` (artifact `crash-beb459bb61fe72fea42052d580b6c49e3335eae5`): subnormal
/// and huge coordinates mixed with small lattice points. `ConvexHull::new` returns
/// `Err(Internal("horizon is not a simple cycle at point 1"))`, which its docs call a bug: the
/// predicates underflow/overflow and give inconsistent signs. Any outcome but `Internal` (a
/// valid hull, or a documented error) would be acceptable here.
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
        Ok(h) => check_hull(&pts, &h).unwrap(),
        Err(pitsil_core::HullError::Internal(m)) => panic!("internal hull failure: {m}"),
        Err(_) => {}
    }
}

/// Found by `fuzz/hull` (artifact `crash-f01e4940dc7c1e514d95fe7eba059c44584c30c3`, input
/// `0201955bab000200010203820302ffffffffffffffffffffff75d0dec0172dfc03a36a949a5b0e73f193cab5d027
/// 56000102380102020202`): five finite points whose coordinates range from 1.3e-212 to 1.4e290, too
/// wide for the power-of-two prescaling. `ConvexHull::new` panics: "index out of bounds: the len
/// is 5 but the index is 4294967295" at pitsil-core `hull.rs:587` (`add_point`, `points[apex]`
/// with `apex = face.furthest == NONE` for a face whose `conf_len != 0`, reached from `run`,
/// hull.rs:577). It must return a valid hull or a documented error, never panic.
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
        Ok(Ok(h)) => assert!(h.vertices.len() >= 4),
        Ok(Err(pitsil_core::HullError::Internal(m))) => panic!("internal hull failure: {m}"),
        Ok(Err(_)) => {}
    }
}

/// Found by `fuzz/hull` (artifact `crash-30bf620e528791a33c8fbe697ca1528a8f648a7c`): a cluster
/// of points near 10878 (differences down to 1.8e-12) plus one point at x = 1.19e103. The
/// largest coordinate is beyond 2^200, so `HullBuilder::build` prescales (094aa06,
/// `power_of_two_scale`) to bring it near 1: the cluster's differences become ~1e-115 and the
/// products of three of them (~1e-345) underflow, so the predicates call non-coplanar points
/// coplanar. `ConvexHull::new` gives vertices [2, 3, 7, 11, 14]; the exact answer (brute
/// force in rational arithmetic, and `ConvexHull::new` of the same set scaled by 2^-242) is
/// [0, 2, 3, 7, 11, 14]. Prescaling the largest coordinate to about 2^100..2^300 instead of 1
/// would leave room for small differences (products of three differences must stay within
/// the normal range).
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

/// Found by `fuzz/operators` (artifact `crash-4c8815af642ec687cbf80b52f3456c33b832a30a`): HPR
/// with spherical flipping (R = 10) from (0, 100, 0) of four points, one of them at
/// y = 1.19e103. The images range from 1.1e-73 to 1.7e30 (below the prescaling threshold).
/// `hpr` returns [0, 2, 3]; the exact answer (rational brute force on the images; also
/// `is_extreme_brute_force`) is [0, 1, 2, 3]. `ConvexHull::new` of the images misses vertex 1.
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

/// Found by `fuzz/read_ply` (artifact `crash-7ff0fa4766c3e9b9a5617ca25601fde23971c8b6`, minimized by
/// hand): ply-rs 0.1.3 panics in `ply_grammar.rs:23` (`n.parse().unwrap()`, `ParseIntError {
/// kind: PosOverflow }`) inside `Parser::read_header`, called unguarded from pitsil-io
/// `ply.rs` `read_ply` (in memory) and `read_ply_stream` (files). It must be an error.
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

/// Found by `fuzz/read_ply` in session 2 (artifact `crash-27625ab58111177ec6f86b2056e67c686dbc56e3`,
/// `format ascii 0.000000500000000000000000000000000000000rojert+ as`), once the fuzz target no
/// longer skipped the inputs of finding 5: the check added for finding 5 looked only at tokens
/// (or `.`-parts) made of digits alone, but ply-rs's grammar parses the longest digit run where
/// a number starts and unwraps the `u64` parse before it looks at what follows, so a digit run
/// beyond `u64` followed by anything else still panicked (`ply_grammar.rs:23`). Each input must
/// be rejected by pitsil-io's own header check ("out of range"), not reach ply-rs (whose
/// panics pitsil-io now also catches, which would give a different error).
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

/// Found by `fuzz/read_las` (artifact `crash-b0ee86fc15b9dda8ba67dcd3f307aabb4e3b6dd9`, 606
/// bytes): a LAZ file (point format byte 130 = compressed pf 2) whose chunk table pointer (8
/// bytes at `offset_to_point_data` = 475) points to byte 512, where the chunk count reads
/// 2,793,866,852. laz 0.13.0 `ChunkTable::read` (chunk_table.rs:154 -> `with_capacity`,
/// chunk_table.rs:279) allocates 16 bytes per chunk up front: 44.7 GB (0xa68706640 bytes),
/// from `las::Reader::new` called by pitsil-io `las_io.rs:73` `read_las`. An allocation
/// failure aborts the process (`guarded` cannot catch it): `pitsil info x.laz` dies with
/// "memory allocation of 44701869632 bytes failed" (SIGABRT). Where the kernel grants the
/// untouched reservation (overcommit), the read fails cleanly later, so the test also checks the
/// largest allocation request. pitsil-io should check the chunk count against the file size
/// before handing the file to `las` (each chunk entry takes at least one byte of the file) and
/// report bad input.
///
/// While the bug is present this test aborts the whole test binary: run it alone
/// (`cargo test -p pitsil-tests --test fuzz_regressions laz -- --ignored`).
const LAZ_HUGE_CHUNK_TABLE: [&str; 13] = [
    "4c41534600000300000000000000f5000000000000000000010400000000000000000000000000000000000000000000",
    "0000000000000000000070697473696c0000020000000000000000000000000000000000000000007700000000000001",
    "db01000001000000821a0007000000070000000000000000000000000000000000000000000000000000000000000000",
    "00000000007069740000000000000000000000000000000000000000fffffff700000000000000000000000000000000",
    "000000000000000000000000000000000000000000000000000200000000000000000000000000000000000000000000",
    "000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000",
    "0000000000006c61737a697020656e636f6465640000bc562e0068747470733a2f2f6c61737a69702e6f726700000000",
    "0000000000000000000002000000020200000000000050c300000000000000000000000000000000006c61737a697020",
    "656e636f6465640000bc562e0068747470733a2f2f6c61737a69702e6f72670000000000000000000000000000020000",
    "00020200000000000050c30000ffffffffffffffffffffffffffffffff02000600140002000800060002510002000000",
    "000000404b4c00c0b4b3ffc0b4b3ff000009010000000001010202030302f4e24d1e19e5640687a6efa32dd57e000000",
    "014e41ae57831d8d722e030000000000000000000000000000000000000000000000000000000000008732acf33247b8",
    "1c404500848979ffdfa7d6c116d5ffffffff000000010000003ce7000000",
];

fn hex(lines: &[&str]) -> Vec<u8> {
    let s: String = lines.concat();
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
        .collect()
}

#[test]
fn laz_absurd_chunk_count_is_an_error() {
    let bytes = hex(&LAZ_HUGE_CHUNK_TABLE);
    assert_eq!(bytes.len(), 606);
    for f in [Format::Las, Format::Laz] {
        let r = pitsil_io::read_bytes(Path::new("x.laz"), &bytes, f, &ReadOptions::default());
        assert!(r.is_err(), "{:?}", r.map(|c| c.positions.len()));
        let big = largest_allocation();
        assert!(
            big < 1 << 30,
            "a 606-byte file made a reader request {big} bytes at once"
        );
    }
    // From a file, as `pitsil info x.laz` reads it: this aborts today with "memory allocation
    // of 44701869632 bytes failed" when the kernel refuses the reservation.
    let path = std::env::temp_dir().join(format!("pitsil-fuzz-regr-{}.laz", std::process::id()));
    std::fs::write(&path, &bytes).unwrap();
    let r = pitsil_io::read(&path, &ReadOptions::default());
    let _ = std::fs::remove_file(&path);
    assert!(r.is_err(), "{:?}", r.map(|c| c.positions.len()));
    let big = largest_allocation();
    assert!(
        big < 1 << 30,
        "a 606-byte file made a reader request {big} bytes at once"
    );
}

/// Found by `fuzz/read_las` (artifact `crash-0d8b632fa231d11880fe2e14f873fa93a89f47d4`, 606
/// bytes): a LAS 1.4 header with one EVLR at byte 514 whose `record_length_after_header` reads
/// 0x74f1032e728d1d (32.9 PB). las 0.11.2 `raw::Vlr::read_from` (`raw/vlr.rs:86`, called from
/// `header/mod.rs:178`) resizes a buffer to that length before reading: `las::Reader::new` at
/// pitsil-io `las_io.rs:73` aborts the process ("memory allocation of 32916093264891165 bytes
/// failed"; `pitsil info x.las` dies the same way). pitsil-io should check the EVLR lengths
/// (start of first EVLR at byte 235, count at 243, each EVLR's u64 length 20 bytes into it)
/// against the file size before handing the file to `las`.
///
/// While the bug is present this test aborts the whole test binary: run it alone
/// (`cargo test -p pitsil-tests --test fuzz_regressions evlr -- --ignored`).
const LAS_HUGE_EVLR: [&str; 13] = [
    "4c4153460000000000000000000000000000000000000000010400000000000000000000000000000000000000000000",
    "0000000000000000000070697473696c0000000000000000000000000000000000000000000000000000000000007701",
    "db01000001000000821a0007000000070000000000000000000000000000000000000048afbc9af2d77a3e48afbc9af2",
    "d77a3e48afbc9af2d77a3e000000000000e03f000000000000e03f000000000000e03f0061737a697020656e636f6465",
    "640000bc562e0068747470733ad9d0939e737a69702e6f72670000000000000000000000000000020000000202000000",
    "00000050c30000ffffffffffffffffffffffffffffffff02000600140002000800060002005102000000000000404b4c",
    "00c0b4b3ffc0b4b3ff000009010000000001010202030302f4e24d1e19e5640687a6efa32dd57e000000014e41ae5783",
    "1d8d722e03f1740000027927972c71b41e877aa982794338648ab4147d0d73516f1caa8732acf33247b91c4045697020",
    "656e636f6465640000bc562e0068747470733ad9d0939e737a69702e6f72670000000000000000000000000000020000",
    "00020200000000000050c30000ffffffffffffffffffffffffffffffff02000600140002000800060002005102000000",
    "000000404b4c00c0b4b3ffc0b4b3ff000009010000000001010202030302f4e24d1e19e5640687a6efa32dd57e000000",
    "014e41ae57831d8d722e03f1740000027927972c71b41e877aa982794338648ab4147d0d73516f1caa8732acf33247b9",
    "1c404500848979ffdfa7303ee92a00000000000000000000000000e03f00",
];

#[test]
fn las_absurd_evlr_length_is_an_error() {
    let bytes = hex(&LAS_HUGE_EVLR);
    assert_eq!(bytes.len(), 606);
    let r = pitsil_io::read_bytes(Path::new("x.las"), &bytes, Format::Las, &ReadOptions::default());
    assert!(r.is_err(), "{:?}", r.map(|c| c.positions.len()));
    let big = largest_allocation();
    assert!(
        big < 1 << 30,
        "a 606-byte file made a reader request {big} bytes at once"
    );
}

/// The LAZ seed of `fuzz/read_las` (7 points, point format 2, one chunk, fixed chunk size 50000).
fn laz_seed() -> Vec<u8> {
    std::fs::read(pitsil_tests::repo_root().join("fuzz/seeds/read_las/seed.laz")).unwrap()
}

/// Reads `bytes` in memory and from a file: both must give the points of the LAZ seed, and no
/// allocation request may reach 1 GiB.
fn assert_reads_like_the_seed(bytes: &[u8], what: &str) {
    let opts = ReadOptions::default();
    let seed = pitsil_io::read_bytes(Path::new("seed.laz"), &laz_seed(), Format::Laz, &opts).unwrap();
    let path = std::env::temp_dir().join(format!("pitsil-fuzz-regr-{what}-{}.laz", std::process::id()));
    std::fs::write(&path, bytes).unwrap();
    let disk = pitsil_io::read(&path, &opts);
    let _ = std::fs::remove_file(&path);
    let mem = pitsil_io::read_bytes(Path::new("x.laz"), bytes, Format::Laz, &opts);
    for (how, r) in [("from a file", disk), ("in memory", mem)] {
        let c = r.unwrap_or_else(|e| panic!("{what}, {how}: {e}"));
        assert_eq!(c.positions, seed.positions, "{what}, {how}");
    }
    let big = largest_allocation();
    assert!(
        big < 1 << 30,
        "{what}: a {}-byte file made a reader request {big} bytes at once",
        bytes.len()
    );
}

/// Found by `fuzz/read_las` in session 2 (artifact `oom-dfe7ad1c208efdcbb0eb0327c0c462a6b9f6ca7f`,
/// minimized: the LAZ seed with the LASzip VLR's chunk size, bytes 441..445, changed from 50000
/// to 0xffffc350 = 4,294,951,760). The parallel LAZ decoder of laz 0.13 (used through
/// `las::LazParallelism::Yes` since cf4da70) trusts the chunk size: `ParLasZipDecompressor::
/// selective` (`parallel/decompression.rs:70`) reserves it in bytes (4.3 GB, where libFuzzer's
/// malloc limit stopped it), then `decompress_many` (line 196) resizes its rest buffer to
/// chunk size x point size: `pitsil info` of this 606-byte file aborted with "memory allocation
/// of 111668745578 bytes failed". The sequential decoder reads the 7 points.
#[test]
fn laz_absurd_chunk_size_is_not_reserved() {
    let mut bytes = laz_seed();
    assert_eq!(&bytes[441..445], &50000u32.to_le_bytes());
    bytes[441..445].copy_from_slice(&0xffff_c350u32.to_le_bytes());
    assert_reads_like_the_seed(&bytes, "chunk-size");
}

/// Same decoder, found while triaging the previous finding (input written with laz 0.13's own
/// `ChunkTable::write_to`, not by the fuzzer): the LAZ seed whose chunk table (at byte 593) says
/// 2,000,000,000 bytes for its only chunk. `ParLasZipDecompressor::decompress_many`
/// (`parallel/decompression.rs:149`) zero-fills a buffer of the chunks' byte counts before
/// reading them: `pitsil info` of this 609-byte file used 1.96 GB of memory for 9 s before "failed
/// to fill whole buffer" (a byte count of 2^31 or more wraps to ~2^64: "capacity overflow"
/// panic). The sequential decoder does not use the byte counts to read.
#[test]
fn laz_chunk_byte_count_beyond_the_file_is_not_allocated() {
    let mut bytes = laz_seed();
    bytes.truncate(593);
    bytes.extend_from_slice(&hex(&["0000000001000000f7b5e85175000000"]));
    assert_reads_like_the_seed(&bytes, "byte-count");
}

/// Found by `fuzz/operators` (artifact `crash-ec0c7b775a97616cfc62ee4a22b30d7530383106`): TPO
/// (γ = 0.5) about the origin of (0, 0, −5e-324), (0, 0, 0) ×3 returned
/// `Hull(NonFinite { index: 0 })` for finite input. Cause: pitsil-core `inversion.rs`
/// `robust_norm` (lines 39–51): for a largest component below 2^-1023 (subnormal) it scales by
/// `2f64.powi(-e)` with `e = floor(log2 m) <= -1024`, which is infinite, so the norm is NaN and
/// `invert_point` gives a NaN image. (Scaling in two steps, or by 2^1022 first, would fix it.)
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

/// Every seed of the fuzz corpora (fuzz/seeds/<target>/) goes through the readers without a
/// panic, with the format its target uses.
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
        let Ok(dir) = std::fs::read_dir(seeds.join(target)) else {
            continue;
        };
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
    assert!(n > 0 || !seeds.is_dir(), "no seeds found in {}", seeds.display());
}

/// Found by `fuzz/hull` in session 2 on the incremental construction (finding 13): subnormal
/// coordinates (5e-324, 1.65e-309) beside coordinates near 2^31. The prescaling kept them normal,
/// but products of three small differences (and the tails of their exact expansions) still
/// underflowed, the predicates lost exactness and the walk's topology broke: `Internal("horizon
/// is not a simple cycle at point 0")`. Magnitudes more than 2^500 apart now give the typed
/// `HullError::OutOfRange` before any predicate runs (both constructions).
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

/// Found by `fuzz/operators` in session 2 (finding 14): HPR with γ = −2 of a finite point
/// 6.7e-250 from the viewpoint maps it to r^γ ≈ 2e498, which overflows, and the error said
/// `Hull(NonFinite { index: 3 })`, blaming a finite input point. It is now
/// `OperatorError::ImageOutOfRange { index: 3 }`, which names the cause.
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

/// Found by `fuzz/operators` in session 2 (finding 15): HPR (γ = −0.5, viewpoint (0, 18, 0)) of
/// points from 4e12 to 6e206 away: the images run from 2^101 down to 2^-222. The hull did not
/// prescale them (the largest was in range), but with coordinates below 2^-200 beside large ones
/// the predicates were no longer exact: both constructions returned a hull with a reflex edge
/// and two extra vertices. Sets whose smallest nonzero coordinate is below 2^-200 are now
/// prescaled too; the answer is that of the images scaled by 2^200 (validated, brute force).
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
