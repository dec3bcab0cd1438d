//! Small decoded sets repeated past the presort threshold (4096 points): the sorted and the
//! in-place builds must give every copy of each extreme point of the small set, nothing else,
//! and a valid hull (split from `hull`, whose small sets run many times faster without it). A
//! reused builder, which keeps its insertion order for a build of as many points, builds the
//! copies in reverse order exactly as a fresh builder does.
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_core::hull::{Algorithm, HullBuilder};
use pitsil_core::validate::check_hull;
use pitsil_core::{ConvexHull, DVec3};
use pitsil_fuzz::{flags_and_points, in_exact_range};

fuzz_target!(|data: &[u8]| {
    let Some((flags, pts)) = flags_and_points(data) else {
        return;
    };
    if !in_exact_range(&pts) {
        return;
    }
    // Bit 0: quickhull for the large set instead of the incremental construction.
    let algorithm = if flags & 1 != 0 {
        Algorithm::Quickhull
    } else {
        Algorithm::Incremental
    };
    let n = pts.len();
    let copies = 4096 / n + 1;
    let big: Vec<DVec3> = (0..copies).flat_map(|_| pts.iter().copied()).collect();
    let mut builder = HullBuilder::new().algorithm(algorithm);
    match (ConvexHull::new(&pts), builder.build(&big, true)) {
        (Ok(small), Ok(h)) => {
            let expect: Vec<u32> = (0..big.len() as u32)
                .filter(|&i| small.vertices.binary_search(&(i % n as u32)).is_ok())
                .collect();
            assert_eq!(h.vertices, expect, "presorted build differs on {copies} copies");
            check_hull(&big, &h).unwrap_or_else(|e| panic!("presorted hull invalid: {e}"));
            // In place: the same hull, triangles included.
            let mut moved = big.clone();
            let ip = HullBuilder::new()
                .algorithm(algorithm)
                .build_in_place(&mut moved, true);
            assert_eq!(ip.as_ref().ok(), Some(&h), "in place differs");
            let reversed: Vec<DVec3> = big.iter().rev().copied().collect();
            let fresh = HullBuilder::new().algorithm(algorithm).build(&reversed, true);
            assert_eq!(builder.build(&reversed, true), fresh, "a reused builder differs");
        }
        (Err(a), Err(b)) => assert_eq!(a, b, "copies change the error"),
        (a, b) => panic!("copies change the outcome: {:?} vs {:?}", a.err(), b.err()),
    }
});
