//! HPR and TPO against brute force, invariances, and the viewpoint rule.

mod common;

use common::{env_u64, Rng};
use pitsil_core::inversion::{invert_point, Inversion};
use pitsil_core::validate::is_extreme_brute_force;
use pitsil_core::{hpr, tpo, DVec3, OperatorError};

/// Brute force: i is selected when its image is an extreme point of images ∪ {origin}.
fn brute(points: &[DVec3], c: DVec3, inv: Inversion) -> Vec<u32> {
    let mut imgs: Vec<DVec3> = points.iter().map(|&p| invert_point(p, c, inv)).collect();
    imgs.push(DVec3::ZERO);
    (0..points.len())
        .filter(|&i| points[i] != c && is_extreme_brute_force(&imgs, i))
        .map(|i| i as u32)
        .collect()
}

fn random_scene(rng: &mut Rng, n: usize) -> Vec<DVec3> {
    (0..n)
        .map(|_| {
            DVec3::new(
                rng.f64() * 2.0 - 1.0,
                rng.f64() * 2.0 - 1.0,
                rng.f64() * 2.0 - 1.0,
            )
        })
        .collect()
}

#[test]
fn hpr_and_tpo_match_brute_force_on_small_scenes() {
    let seed = env_u64("PITSIL_TEST_SEED", 5);
    let cases = env_u64("PITSIL_TEST_CASES", 3000) / 3;
    let mut rng = Rng(seed);
    for case in 0..cases {
        let n = 5 + rng.below(10) as usize;
        let pts = random_scene(&mut rng, n);
        let c = DVec3::new(rng.f64() * 6.0 - 3.0, rng.f64() * 6.0 - 3.0, 3.0 + rng.f64());
        for inv in [
            Inversion::Exponential { gamma: -0.5 },
            Inversion::Exponential { gamma: -1e-3 },
            Inversion::SphericalFlip { radius: 20.0 },
        ] {
            match hpr(&pts, c, inv) {
                Ok(v) => assert_eq!(v, brute(&pts, c, inv), "case {case} {inv:?}"),
                Err(OperatorError::Hull(_)) => {}
                Err(e) => panic!("case {case}: {e}"),
            }
        }
        let gamma = [0.5, 1e-3][case as usize % 2];
        let inv = Inversion::Exponential { gamma };
        if let Ok(v) = tpo(&pts, c * 0.1, gamma) {
            assert_eq!(v, brute(&pts, c * 0.1, inv), "case {case} tpo");
        }
    }
}

#[test]
fn parameters_out_of_range_are_errors() {
    let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
    assert!(matches!(
        hpr(&pts, DVec3::ZERO, Inversion::Exponential { gamma: 0.1 }),
        Err(OperatorError::BadParameter(_))
    ));
    assert!(matches!(
        hpr(&pts, DVec3::ZERO, Inversion::SphericalFlip { radius: -1.0 }),
        Err(OperatorError::BadParameter(_))
    ));
    assert!(matches!(
        tpo(&pts, DVec3::ZERO, 1.0),
        Err(OperatorError::BadParameter(_))
    ));
    assert!(matches!(
        tpo(&pts, DVec3::ZERO, -0.1),
        Err(OperatorError::BadParameter(_))
    ));
    assert!(matches!(
        hpr(
            &pts,
            DVec3::new(f64::NAN, 0.0, 0.0),
            Inversion::Exponential { gamma: -0.1 }
        ),
        Err(OperatorError::NonFiniteViewpoint)
    ));
}

#[test]
fn a_point_at_the_viewpoint_is_never_selected() {
    let c = DVec3::new(0.0, 0.0, 5.0);
    let mut pts = vec![DVec3::X, DVec3::Y, -DVec3::X, -DVec3::Y, DVec3::Z, c, c];
    let v = hpr(&pts, c, Inversion::Exponential { gamma: -0.1 }).unwrap();
    assert!(!v.contains(&5) && !v.contains(&6));
    pts.push(DVec3::new(0.0, 0.0, 0.5));
    let t = tpo(&pts, c, 0.5).unwrap();
    assert!(!t.contains(&5) && !t.contains(&6));
}

#[test]
fn invariant_under_power_of_two_scaling_about_c_and_translation() {
    let mut rng = Rng(11);
    let mut differ = 0usize;
    let mut total = 0usize;
    for _ in 0..40 {
        let pts: Vec<DVec3> = (0..2000).map(|_| rng.unit() * (1.0 + 0.2 * rng.f64())).collect();
        let c = DVec3::new(0.3, -0.2, 4.0);
        let inv = Inversion::Exponential { gamma: -1e-3 };
        let base = hpr(&pts, c, inv).unwrap();
        for s in [0.25, 2.0, 1024.0] {
            let scaled: Vec<DVec3> = pts.iter().map(|&p| c + (p - c) * s).collect();
            let v = hpr(&scaled, c, inv).unwrap();
            differ += symmetric_difference(&base, &v);
            total += base.len();
        }
        // Translate scene and viewpoint together by a power of two (exact in these ranges).
        let t = DVec3::new(8.0, -16.0, 32.0);
        let moved: Vec<DVec3> = pts.iter().map(|&p| p + t).collect();
        let v = hpr(&moved, c + t, inv).unwrap();
        differ += symmetric_difference(&base, &v);
        total += base.len();
    }
    // Only near-ties may flip (the inversion rounds): well under 0.1 %.
    assert!(differ * 1000 < total, "{differ} of {total} differ");
}

fn symmetric_difference(a: &[u32], b: &[u32]) -> usize {
    let sa: std::collections::HashSet<_> = a.iter().collect();
    let sb: std::collections::HashSet<_> = b.iter().collect();
    sa.symmetric_difference(&sb).count()
}

#[test]
fn extreme_coordinates_do_not_overflow() {
    // The same scene at every scale (the inversion is scale-free up to rounding): the answer
    // at scale 1, and at the extremes of the f64 range.
    let scene = |s: f64| -> (Vec<DVec3>, DVec3) {
        let pts = [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            -DVec3::X,
            DVec3::new(0.1, 0.1, -0.5),
            // Behind Z on the ray from the viewpoint: hidden.
            DVec3::new(0.0, 0.0, 0.5),
        ]
        .iter()
        .map(|&p| p * s)
        .collect();
        (pts, DVec3::new(0.0, 0.0, 4.0) * s)
    };
    let inv = Inversion::Exponential { gamma: -1e-3 };
    let (pts, c) = scene(1.0);
    let expect = hpr(&pts, c, inv).unwrap();
    assert_eq!(expect, [0, 1, 2, 3, 4]);
    for s in [1e-300, 1e-9, 1e9, 1e300] {
        let (pts, c) = scene(s);
        assert_eq!(hpr(&pts, c, inv).unwrap(), expect, "scale {s}");
    }
}

#[test]
fn an_image_that_overflows_is_named_by_its_position() {
    use pitsil_core::inversion::LogPolar;
    use pitsil_core::operators::OperatorContext;
    let mut rays: Vec<LogPolar> = (0..50)
        .map(|i| {
            let t = i as f64 * 0.7;
            LogPolar::of(DVec3::new(t.cos(), t.sin(), 1.0 + (i % 3) as f64), DVec3::ZERO)
        })
        .collect();
    // exp(0.9 · 900) overflows f64: positions 17 and 31.
    rays[31].ln_r = 900.0;
    rays[17].ln_r = 900.0;
    let mut ctx = OperatorContext::new();
    assert_eq!(
        ctx.hull_of_log_polar(&rays, 0.9, None),
        Err(OperatorError::ImageOutOfRange { index: 17 })
    );
    // Through a subset the position is the subset's.
    let subset: Vec<u32> = (10..40).collect();
    assert_eq!(
        ctx.hull_of_log_polar(&rays, 0.9, Some(&subset)),
        Err(OperatorError::ImageOutOfRange { index: 7 })
    );
    rays[17].ln_r = 0.5;
    rays[31].ln_r = 0.5;
    assert!(ctx.hull_of_log_polar(&rays, 0.9, None).is_ok());
}
