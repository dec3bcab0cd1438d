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
