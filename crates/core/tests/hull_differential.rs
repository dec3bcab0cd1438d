//! Differential tests: the quickhull against the brute-force Carathéodory oracle, validated.
//! Seed and case count: `PITSIL_TEST_SEED`, `PITSIL_TEST_CASES` (default 3000).

mod common;

use common::{env_u64, small_case, Rng};
use pitsil_core::validate::{check_hull, is_extreme_brute_force};
use pitsil_core::{ConvexHull, DVec3, HullError};

fn brute(points: &[DVec3]) -> Vec<u32> {
    (0..points.len())
        .filter(|&i| is_extreme_brute_force(points, i))
        .map(|i| i as u32)
        .collect()
}

fn check_case(points: &[DVec3], what: &str) -> Option<Vec<u32>> {
    match ConvexHull::new(points) {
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
            // Subnormal results are rounded; only compare where the scaling was exact.
            let exact = pts.iter().zip(&scaled).all(|(p, q)| (*q / s) == *p);
            if exact {
                assert_eq!(got, base, "case {case} scale 2^{e}");
            }
        }
    }
}
