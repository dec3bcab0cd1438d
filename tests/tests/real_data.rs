//! HPR on real models: the hull of the images is validated (manifold, Euler, exact convexity,
//! every image on or inside, vertex set = extreme points) and `hpr` must agree with it.

use pitsil_core::inversion::{invert_point, Inversion};
use pitsil_core::validate::check_hull;
use pitsil_core::{hpr, ConvexHull, DVec3};
use pitsil_tests::{load_points, repo_root, shared_data};

fn check_model(points: &[DVec3], name: &str) {
    let (mut lo, mut hi) = (points[0], points[0]);
    for &p in points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let centre = (lo + hi) * 0.5;
    let diag = (hi - lo).length();
    for (k, dir) in [DVec3::Z, DVec3::new(1.0, 0.5, 0.3).normalize()]
        .iter()
        .enumerate()
    {
        let c = centre + *dir * 1.5 * diag;
        // One exponent per view keeps the O(points x faces) containment check affordable.
        {
            let gamma = [-1e-5, -1e-4][k];
            let inv = Inversion::Exponential { gamma };
            let mut imgs: Vec<DVec3> = points.iter().map(|&p| invert_point(p, c, inv)).collect();
            imgs.push(DVec3::ZERO);
            let hull = ConvexHull::new(&imgs).unwrap();
            check_hull(&imgs, &hull).unwrap_or_else(|e| panic!("{name} view {k} gamma {gamma}: {e}"));
            let expect: Vec<u32> = hull
                .vertices
                .iter()
                .copied()
                .filter(|&i| (i as usize) < points.len())
                .collect();
            let got = hpr(points, c, inv).unwrap();
            assert_eq!(got, expect, "{name} view {k} gamma {gamma}");
            eprintln!(
                "{name} view {k} gamma {gamma}: {} of {} visible",
                got.len(),
                points.len()
            );
        }
    }
}

#[test]
fn bunny_in_the_repo() {
    let pts = load_points(&repo_root().join("data/bunny.ply"));
    assert_eq!(pts.len(), 35_947);
    check_model(&pts, "bunny");
}

#[test]
fn shared_models() {
    let Some(d) = shared_data() else { return };
    for f in ["pmp_armadillo_low.xyz", "cyberware_horse.ply"] {
        let mut pts = load_points(&d.join(f));
        // Keep the check O(n·faces) affordable: every third point of the horse.
        if pts.len() > 20_000 {
            pts = pts.into_iter().step_by(3).collect();
        }
        check_model(&pts, f);
    }
}

/// HPR and TPO are invariant under scaling the scene about C and under moving scene and C
/// together; in floating point only near-ties may flip. Reports how many points differ.
#[test]
fn scaling_and_translation_flip_only_near_ties_on_real_data() {
    let pts = load_points(&repo_root().join("data/bunny.ply"));
    let c = DVec3::new(0.0, 0.1, 0.6);
    for inv in [
        Inversion::Exponential { gamma: -1e-4 },
        Inversion::Exponential { gamma: -1e-5 },
    ] {
        let base = hpr(&pts, c, inv).unwrap();
        let mut report = Vec::new();
        for k in [-20, -3, 1, 4, 30] {
            let s = 2f64.powi(k);
            let scaled: Vec<DVec3> = pts.iter().map(|&p| c + (p - c) * s).collect();
            let got = hpr(&scaled, c, inv).unwrap();
            let d = differ(&base, &got);
            report.push(format!("2^{k}: {d}"));
            assert!(
                d * 1000 <= base.len(),
                "{inv:?} scale 2^{k}: {d} of {} differ",
                base.len()
            );
        }
        let t = DVec3::new(64.0, -32.0, 16.0);
        let moved: Vec<DVec3> = pts.iter().map(|&p| p + t).collect();
        let d = differ(&base, &hpr(&moved, c + t, inv).unwrap());
        report.push(format!("translated: {d}"));
        assert!(d * 1000 <= base.len());
        eprintln!(
            "bunny {inv:?}: {} visible; points that differ: {}",
            base.len(),
            report.join(", ")
        );
    }
}

fn differ(a: &[u32], b: &[u32]) -> usize {
    let sa: std::collections::HashSet<_> = a.iter().collect();
    let sb: std::collections::HashSet<_> = b.iter().collect();
    sa.symmetric_difference(&sb).count()
}
