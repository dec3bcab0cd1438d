//! The exact hull against the validator and the brute-force oracle on small decoded sets (the
//! same sets repeated past the presort threshold are `hull_big`'s).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_core::hull::{direction_order, Algorithm, HullBuilder};
use pitsil_core::validate::{check_hull, is_extreme_brute_force};
use pitsil_core::{ConvexHull, DVec3, HullError};
use pitsil_fuzz::{
    all_collinear, all_coplanar, distinct, flags_and_points, in_exact_range, scaled_into_exact_range,
};

fuzz_target!(|data: &[u8]| {
    let Some((flags, pts)) = flags_and_points(data) else {
        return;
    };
    check(&pts);
    if !in_exact_range(&pts) {
        return;
    }
    // Bit 0: the same set reversed must give the same vertex set.
    if flags & 1 != 0 {
        let n = pts.len() as u32;
        let rev: Vec<DVec3> = pts.iter().rev().copied().collect();
        if let (Ok(a), Ok(b)) = (ConvexHull::new(&pts), ConvexHull::new(&rev)) {
            let mut mapped: Vec<u32> = b.vertices.iter().map(|&v| n - 1 - v).collect();
            mapped.sort_unstable();
            assert_eq!(a.vertices, mapped, "vertex set depends on the input order");
        }
    }
    // Always: quickhull gives the same outcome as the incremental construction, and so does
    // the incremental construction taking the points in direction order about one of them, with
    // a prefix of "likely" vertices (bit 2 picks the prefix length).
    {
        let inc = ConvexHull::new(&pts).map(|h| h.vertices);
        let qh = HullBuilder::new().algorithm(Algorithm::Quickhull).vertices(&pts);
        assert_eq!(inc, qh, "quickhull and the incremental construction disagree");
        let order = direction_order(&pts, pts[(flags >> 3) as usize % pts.len()]);
        let sorted: Vec<DVec3> = order.iter().map(|&i| pts[i as usize]).collect();
        let likely = if flags & 4 != 0 { pts.len() / 2 } else { 0 };
        let pre = HullBuilder::new()
            .build_presorted(&sorted, likely, true)
            .map(|h| {
                check_hull(&sorted, &h).unwrap_or_else(|e| panic!("presorted hull invalid: {e}"));
                let mut v: Vec<u32> = h.vertices.iter().map(|&k| order[k as usize]).collect();
                v.sort_unstable();
                v
            });
        match (&inc, &pre) {
            (Ok(a), Ok(b)) => assert_eq!(a, b, "the given order changes the vertex set"),
            (Err(_), Err(_)) => {}
            (a, b) => panic!("the given order changes the outcome: {a:?} vs {b:?}"),
        }
    }
});

const BRUTE_MAX: usize = 16;

fn check(pts: &[DVec3]) {
    let first_bad = pts.iter().position(|p| !p.is_finite());
    // Finding 4 (fixed; fuzz_regressions.rs, hull_wide_dynamic_range_index_out_of_bounds):
    // finite sets whose coordinates span more than the exact range, so that the hull cannot
    // prescale them, could panic (index out of bounds in quickhull's add_point). They are checked
    // like any other set: no panic, no Internal error.
    let result = ConvexHull::new(pts);
    if let Some(i) = first_bad {
        assert_eq!(result, Err(HullError::NonFinite { index: i }), "points {pts:?}");
        return;
    }
    if !in_exact_range(pts) {
        // Outside the range where f64 orientation predicates are exact (overflow/underflow):
        // no oracle, but no panic and no internal failure either.
        // Finding 3 (fixed; fuzz_regressions.rs, hull_subnormal_coordinates_internal_error):
        // underflow in the predicates broke the horizon ("horizon is not a simple cycle").
        if let Err(HullError::Internal(m)) = &result {
            panic!("internal hull failure: {m}\npoints {pts:?}");
        }
        // The hull prescales huge or tiny sets by a power of two (exact): the outcome must be
        // that of the set scaled into the exact range, when its dynamic range allows
        // (regression: fuzz_regressions.rs, hull_huge_coordinates_*).
        if let Some(scaled) = scaled_into_exact_range(pts) {
            let expect = ConvexHull::new(&scaled).map(|h| h.vertices);
            let got = result.map(|h| h.vertices);
            // Finding 9 (fixed; fuzz_regressions.rs, hull_prescaling_underflows_small_differences):
            // the hull prescaled to a largest coordinate near 1, where small differences
            // underflowed. An Internal error on the rescaled set fails here too.
            assert_eq!(
                got, expect,
                "power-of-two scaling changes the hull\npoints {pts:?}"
            );
        }
        return;
    }
    let d = distinct(pts);
    match result {
        Ok(h) => {
            check_hull(pts, &h).unwrap_or_else(|e| panic!("invalid hull: {e}\npoints {pts:?}"));
            // The brute force costs O(n^5): up to BRUTE_MAX points (beyond, check_hull's own
            // Caratheodory test of every corner is the oracle for the vertex set).
            if pts.len() <= BRUTE_MAX {
                let brute: Vec<u32> = (0..pts.len())
                    .filter(|&i| is_extreme_brute_force(pts, i))
                    .map(|i| i as u32)
                    .collect();
                assert_eq!(
                    h.vertices, brute,
                    "vertices differ from brute force\npoints {pts:?}"
                );
            }
            let only = HullBuilder::new()
                .vertices(pts)
                .expect("vertices-only build failed");
            assert_eq!(only, h.vertices, "vertices-only build differs");
            assert!(
                d.len() >= 4 && !all_coplanar(&d),
                "hull of a flat set\npoints {pts:?}"
            );
        }
        Err(HullError::TooFewPoints { distinct: k }) => {
            assert_eq!(k, d.len(), "wrong distinct count\npoints {pts:?}");
            assert!(k < 4, "TooFewPoints with {k} distinct points");
        }
        Err(HullError::Collinear) => {
            assert!(
                d.len() >= 4 && all_collinear(&d),
                "Collinear for non-collinear\npoints {pts:?}"
            )
        }
        Err(HullError::Coplanar) => assert!(
            d.len() >= 4 && !all_collinear(&d) && all_coplanar(&d),
            "Coplanar for a non-coplanar or collinear set\npoints {pts:?}"
        ),
        Err(HullError::OutOfRange { min, max }) => assert!(
            min < f64::MIN_POSITIVE || max > 2f64.powi(340),
            "OutOfRange for coordinates from {min:e} to {max:e}\npoints {pts:?}"
        ),
        Err(e) => panic!("unexpected error {e:?}\npoints {pts:?}"),
    }
}
