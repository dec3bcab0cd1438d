//! Differential tests: both hull algorithms against the brute-force Carathéodory oracle and
//! against each other, validated.
//! Seed and case count: `PITSIL_TEST_SEED`, `PITSIL_TEST_CASES` (default 3000).

mod common;

use common::{env_u64, small_case, Rng};
use pitsil_core::hull::{Algorithm, HullBuilder};
use pitsil_core::validate::{check_hull, is_extreme_brute_force};
use pitsil_core::{ConvexHull, DVec3, HullError};

fn brute(points: &[DVec3]) -> Vec<u32> {
    (0..points.len())
        .filter(|&i| is_extreme_brute_force(points, i))
        .map(|i| i as u32)
        .collect()
}

/// The default (incremental) hull, checked against brute force, and quickhull's answer,
/// which must be the same.
fn check_case(points: &[DVec3], what: &str) -> Option<Vec<u32>> {
    let inc = check_with(points, what, Algorithm::Incremental);
    let qh = check_with(points, &format!("{what} (quickhull)"), Algorithm::Quickhull);
    assert_eq!(inc, qh, "{what}: the algorithms disagree");
    inc
}

fn check_with(points: &[DVec3], what: &str, algorithm: Algorithm) -> Option<Vec<u32>> {
    match HullBuilder::new().algorithm(algorithm).build(points, true) {
        Ok(h) => {
            if let Err(e) = check_hull(points, &h) {
                panic!("{what}: validator: {e}\npoints: {points:?}");
            }
            assert_eq!(
                h.vertices,
                brute(points),
                "{what}: vertex set differs\npoints: {points:?}"
            );
            Some(h.vertices)
        }
        Err(HullError::Coplanar | HullError::Collinear | HullError::TooFewPoints { .. }) => {
            // Then no four points span a tetrahedron.
            let b = brute(points);
            assert!(
                b.len() < 4 || points.windows(1).len() < 4 || degenerate(points),
                "{what}: hull refused a 3-dimensional set {points:?}"
            );
            None
        }
        Err(e) => panic!("{what}: unexpected error {e}\npoints: {points:?}"),
    }
}

fn degenerate(points: &[DVec3]) -> bool {
    use pitsil_core::predicates::above;
    let n = points.len();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for l in 0..n {
                    if above(points[i], points[j], points[k], points[l]) != std::cmp::Ordering::Equal {
                        return false;
                    }
                }
            }
        }
    }
    true
}

#[test]
fn random_small_sets_match_brute_force() {
    let seed = env_u64("PITSIL_TEST_SEED", 20261214);
    let cases = env_u64("PITSIL_TEST_CASES", 3000);
    let mut rng = Rng(seed);
    for case in 0..cases {
        let kind = case % 6;
        let pts = small_case(&mut rng, kind);
        let what = format!("seed {seed} case {case} kind {kind}");
        let base = check_case(&pts, &what);
        // Power-of-two scalings are exact: the answer must not change at all.
        for s in [2f64.powi(-30), 2f64.powi(30), 2f64.powi(-60), 2f64.powi(90)] {
            let scaled: Vec<DVec3> = pts.iter().map(|&p| p * s).collect();
            let got = check_case(&scaled, &format!("{what} scale {s:e}"));
            assert_eq!(got, base, "{what}: scaling by {s:e} changed the vertex set");
        }
        // Decimal scalings round; general-position kinds keep their answer.
        if kind == 0 {
            for s in [1e-9, 1e9] {
                let scaled: Vec<DVec3> = pts.iter().map(|&p| p * s).collect();
                assert_eq!(check_case(&scaled, &format!("{what} scale {s:e}")), base);
            }
        }
    }
}

#[test]
fn degenerate_inputs_give_typed_errors() {
    let p = DVec3::new(1.0, 2.0, 3.0);
    assert_eq!(ConvexHull::new(&[]), Err(HullError::TooFewPoints { distinct: 0 }));
    assert_eq!(
        ConvexHull::new(&[p; 10]),
        Err(HullError::TooFewPoints { distinct: 1 })
    );
    assert_eq!(
        ConvexHull::new(&[p, p, DVec3::ZERO]),
        Err(HullError::TooFewPoints { distinct: 2 })
    );
    let line: Vec<DVec3> = (0..10).map(|i| DVec3::splat(i as f64 * 0.1)).collect();
    // 0.1*i is not exactly collinear in floating point for every i; use exact multiples.
    let line2: Vec<DVec3> = (0..10)
        .map(|i| DVec3::new(i as f64, 2.0 * i as f64, -3.0 * i as f64))
        .collect();
    assert_eq!(ConvexHull::new(&line2), Err(HullError::Collinear));
    let _ = line;
    let plane: Vec<DVec3> = (0..30)
        .map(|i| DVec3::new((i % 6) as f64, (i / 6) as f64, 7.0))
        .collect();
    assert_eq!(ConvexHull::new(&plane), Err(HullError::Coplanar));
    let tri = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::X, DVec3::Y];
    assert_eq!(
        ConvexHull::new(&tri),
        Err(HullError::TooFewPoints { distinct: 3 })
    );
    let mut bad = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    bad.push(DVec3::new(0.0, f64::NAN, 0.0));
    assert_eq!(ConvexHull::new(&bad), Err(HullError::NonFinite { index: 4 }));
    bad[4] = DVec3::new(f64::INFINITY, 0.0, 0.0);
    assert_eq!(ConvexHull::new(&bad), Err(HullError::NonFinite { index: 4 }));
}

#[test]
fn larger_structured_sets_validate() {
    let mut rng = Rng(7);
    // Lattice cube 6x6x6: only the 8 corners are extreme.
    let lattice: Vec<DVec3> = (0..216)
        .map(|i| DVec3::new((i % 6) as f64, ((i / 6) % 6) as f64, (i / 36) as f64))
        .collect();
    let h = ConvexHull::new(&lattice).unwrap();
    check_hull(&lattice, &h).unwrap();
    assert_eq!(h.vertices.len(), 8);
    // Exactly cospherical lattice points: all extreme.
    let sph = common::cospherical_lattice();
    let sph: Vec<DVec3> = sph.into_iter().filter(|p| p.length_squared() == 50.0).collect();
    let h = ConvexHull::new(&sph).unwrap();
    check_hull(&sph, &h).unwrap();
    assert_eq!(h.vertices.len(), sph.len());
    // Thin shell of 5000 points with the origin, like an HPR image.
    let mut shell: Vec<DVec3> = (0..5000).map(|_| rng.unit() * (1.0 - 1e-5 * rng.f64())).collect();
    shell.push(DVec3::ZERO);
    let h = ConvexHull::new(&shell).unwrap();
    check_hull(&shell, &h).unwrap();
}

/// Sets large enough for the spatial presort (4096 points and more), with the degeneracies of
/// the small cases: both algorithms validate and agree.
#[test]
fn presorted_structured_sets_agree_between_algorithms() {
    let mut rng = Rng(11);
    let lattice: Vec<DVec3> = (0..20 * 20 * 20)
        .map(|i| DVec3::new((i % 20) as f64, ((i / 20) % 20) as f64, (i / 400) as f64))
        .collect();
    let cube_surface: Vec<DVec3> = (0..6000)
        .map(|_| {
            let mut p = DVec3::new(rng.below(9) as f64, rng.below(9) as f64, rng.below(9) as f64);
            let axis = rng.below(3) as usize;
            p[axis] = if rng.below(2) == 0 { 0.0 } else { 8.0 };
            p
        })
        .collect();
    let sph = common::cospherical_lattice();
    let mut cospherical: Vec<DVec3> = (0..5000).map(|i| sph[i % sph.len()]).collect();
    cospherical.extend((0..500).map(|_| DVec3::new(rng.f64(), rng.f64(), rng.f64())));
    let mut shell: Vec<DVec3> = (0..20_000)
        .map(|_| rng.unit() * (1.0 - 1e-5 * rng.f64()))
        .collect();
    shell.push(DVec3::ZERO);
    let mut dup_shell = shell.clone();
    dup_shell.extend_from_slice(&shell[..3000]);
    let mut half_plane: Vec<DVec3> = (0..5000)
        .map(|_| DVec3::new(rng.below(30) as f64, rng.below(30) as f64, 0.0))
        .collect();
    half_plane.extend((0..5000).map(|_| DVec3::new(rng.f64() * 29.0, rng.f64() * 29.0, rng.f64() * 5.0)));
    for (name, pts) in [
        ("lattice", &lattice),
        ("cube surface", &cube_surface),
        ("cospherical", &cospherical),
        ("shell", &shell),
        ("shell with duplicates", &dup_shell),
        ("lattice plane under random points", &half_plane),
    ] {
        let a = HullBuilder::new().build(pts, true).unwrap();
        check_hull(pts, &a).unwrap_or_else(|e| panic!("{name}: {e}"));
        let b = HullBuilder::new()
            .algorithm(Algorithm::Quickhull)
            .build(pts, true)
            .unwrap();
        check_hull(pts, &b).unwrap_or_else(|e| panic!("{name} (quickhull): {e}"));
        assert_eq!(a.vertices, b.vertices, "{name}");
        // In place: the same hull, triangles included, for both algorithms, and the slice
        // keeps the same points.
        for algorithm in [Algorithm::Incremental, Algorithm::Quickhull] {
            let mut moved = pts.clone();
            let c = HullBuilder::new()
                .algorithm(algorithm)
                .build_in_place(&mut moved, true)
                .unwrap();
            let d = HullBuilder::new().algorithm(algorithm).build(pts, true).unwrap();
            assert_eq!(c, d, "{name} in place ({algorithm:?})");
            let key = |p: &DVec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            let mut x: Vec<_> = moved.iter().map(key).collect();
            let mut y: Vec<_> = pts.iter().map(key).collect();
            x.sort_unstable();
            y.sort_unstable();
            assert_eq!(x, y, "{name}: in place keeps the points");
        }
    }
    assert_eq!(
        HullBuilder::new().vertices(&lattice).unwrap().len(),
        8,
        "a lattice cube has 8 extreme points"
    );
}

/// A first tetrahedron so flat that no f64 point lies strictly inside it: the incremental
/// construction has no centre to walk from and must hand over to quickhull, with the same answer.
#[test]
fn flat_first_tetrahedron_falls_back() {
    // Near 2^52 the coordinates are integers; d is one unit off the plane x = y of a, b, c,
    // so every point strictly inside has 0 < x − y < 1: none is representable.
    let k = 2f64.powi(52);
    let mut pts = vec![
        DVec3::new(k, k, 0.0),
        DVec3::new(k + 4.0, k + 4.0, 0.0),
        DVec3::new(k, k, 4.0),
        DVec3::new(k + 1.0, k, 1.0),
    ];
    pts.push(DVec3::new(k + 2.0, k + 2.0, 0.0));
    pts.push(DVec3::new(k + 1.0, k + 1.0, 1.0));
    let h = ConvexHull::new(&pts).unwrap();
    check_hull(&pts, &h).unwrap();
    assert_eq!(h.vertices, vec![0, 1, 2, 3]);
    assert_eq!(h.vertices, brute(&pts));
}

#[test]
fn huge_and_tiny_coordinates_keep_the_answer() {
    let mut rng = Rng(3);
    for case in 0..200 {
        let pts = small_case(&mut rng, case % 6);
        let base = ConvexHull::new(&pts).map(|h| h.vertices);
        for e in [-1060, -900, -600, -300, 300, 600, 900, 1000] {
            let s = 2f64.powi(e / 2) * 2f64.powi(e - e / 2);
            let scaled: Vec<DVec3> = pts
                .iter()
                .map(|&p| p * 2f64.powi(e / 2) * 2f64.powi(e - e / 2))
                .collect();
            if scaled.iter().any(|p| !p.is_finite()) {
                continue;
            }
            let got = ConvexHull::new(&scaled).map(|h| h.vertices);
            let mut moved = scaled.clone();
            let in_place = HullBuilder::new()
                .build_in_place(&mut moved, false)
                .map(|h| h.vertices);
            assert_eq!(in_place, got, "case {case} scale 2^{e} in place");
            // Subnormal results are rounded; only compare where the scaling was exact.
            let exact = pts.iter().zip(&scaled).all(|(p, q)| (*q / s) == *p);
            if exact {
                assert_eq!(got, base, "case {case} scale 2^{e}");
            }
        }
    }
}

/// `build_presorted` gives the same vertex set whatever the order and the likely prefix.
#[test]
fn presorted_orders_and_likely_prefixes_give_the_same_hull() {
    use pitsil_core::hull::direction_order;
    let mut rng = Rng(5);
    for case in 0..40u64 {
        let n = 50 + 400 * (case as usize % 5);
        let mut pts: Vec<DVec3> = (0..n).map(|_| rng.unit() * (1.0 - 1e-5 * rng.f64())).collect();
        if case % 2 == 0 {
            pts.extend(small_case(&mut rng, case % 6));
        }
        let expect = HullBuilder::new().vertices(&pts).unwrap();
        let centre = if case % 3 == 0 {
            DVec3::ZERO
        } else {
            DVec3::new(0.3, -0.2, 0.1)
        };
        let order = direction_order(&pts, centre);
        let sorted: Vec<DVec3> = order.iter().map(|&i| pts[i as usize]).collect();
        for likely in [0, 1, n / 3, pts.len()] {
            for algorithm in [Algorithm::Incremental, Algorithm::Quickhull] {
                let h = HullBuilder::new()
                    .algorithm(algorithm)
                    .build_presorted(&sorted, likely, true)
                    .unwrap();
                check_hull(&sorted, &h).unwrap();
                let mut back: Vec<u32> = h.vertices.iter().map(|&k| order[k as usize]).collect();
                back.sort_unstable();
                assert_eq!(back, expect, "case {case} likely {likely} {algorithm:?}");
            }
        }
    }
}

/// One workspace building hull after hull of as many points (its insertion order is kept from
/// one build to the next), with other sizes, likely prefixes and presorting builds between
/// them: every hull is the one a fresh workspace builds, and valid.
#[test]
fn a_reused_workspace_builds_each_hull_afresh() {
    let mut rng = Rng(11);
    let n = 6000;
    let mut reused = HullBuilder::new();
    for case in 0..12u64 {
        let len = if case % 4 == 3 { n / 2 } else { n };
        // Shells of different thickness, so that each set has other vertices and another
        // first tetrahedron.
        let depth = [1e-5, 1e-2, 0.3][case as usize % 3];
        let pts: Vec<DVec3> = (0..len).map(|_| rng.unit() * (1.0 - depth * rng.f64())).collect();
        let likely = if case % 5 == 4 { len / 3 } else { 0 };
        let h = if case % 6 == 5 {
            reused.build(&pts, true).unwrap()
        } else {
            reused.build_presorted(&pts, likely, true).unwrap()
        };
        check_hull(&pts, &h).unwrap_or_else(|e| panic!("case {case}: {e}"));
        let fresh = HullBuilder::new().build_presorted(&pts, likely, true).unwrap();
        assert_eq!(h.vertices, fresh.vertices, "case {case}");
    }
}

/// A cancelled token stops a large build in either construction: from the start (the
/// presorted build has no presort, so the constructions' own checks answer), and from another
/// thread while the build runs; the workspace then builds the same hull as a fresh one.
#[test]
fn a_cancelled_token_stops_a_large_build() {
    use pitsil_core::cancel::CancelToken;
    use std::sync::{Arc, Barrier};
    let mut rng = Rng(41);
    let pts: Vec<DVec3> = (0..1_000_000).map(|_| rng.unit()).collect();
    let expect = HullBuilder::new().vertices(&pts[..20_000]).unwrap();
    for algorithm in [Algorithm::Incremental, Algorithm::Quickhull] {
        let mut b = HullBuilder::new().algorithm(algorithm);
        let token = CancelToken::new();
        token.cancel();
        b.set_cancel(Some(token));
        assert_eq!(
            b.build_presorted(&pts, 0, false),
            Err(HullError::Cancelled),
            "{algorithm:?}"
        );
        assert_eq!(b.vertices(&pts), Err(HullError::Cancelled), "{algorithm:?}");
        // Cancelled while it runs: the builder starts right after the barrier.
        let token = CancelToken::new();
        b.set_cancel(Some(token.clone()));
        let start = Arc::new(Barrier::new(2));
        let go = start.clone();
        let shared = Arc::new(pts.clone());
        let worker = std::thread::spawn(move || {
            go.wait();
            let r = b.vertices(&shared);
            (b, r)
        });
        start.wait();
        token.cancel();
        let (mut b, r) = worker.join().unwrap();
        assert_eq!(r, Err(HullError::Cancelled), "{algorithm:?}");
        b.set_cancel(None);
        assert_eq!(b.vertices(&pts[..20_000]).unwrap(), expect, "{algorithm:?}");
    }
}
