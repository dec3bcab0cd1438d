//! qhull's `rbox` generators as fixtures (files made with qhull-bin's `rbox`, the command is on the
//! first line of each): sphere, cube surface with corners, a rotated lattice, a near-cylinder, a
//! spiral, cube corners with a 1e-6 perturbation. Each is validated, and power-of-two scalings
//! must give the same vertex set.

use pitsil_core::validate::check_hull;
use pitsil_core::{ConvexHull, DVec3};

fn read(name: &str) -> Vec<DVec3> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let _header = lines.next();
    let n: usize = lines.next().unwrap().trim().parse().unwrap();
    let pts: Vec<DVec3> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            DVec3::new(v[0], v[1], v[2])
        })
        .collect();
    assert_eq!(pts.len(), n, "{name}");
    pts
}

#[test]
fn rbox_fixtures_validate_and_scale() {
    for name in [
        "rbox_sphere_400.txt",
        "rbox_cube_surface_corners.txt",
        "rbox_lattice_m345.txt",
        "rbox_cylinder_g1e-4.txt",
        "rbox_spiral.txt",
        "rbox_cube_corners_g1e-6.txt",
    ] {
        let pts = read(name);
        let h = ConvexHull::new(&pts).unwrap();
        check_hull(&pts, &h).unwrap_or_else(|e| panic!("{name}: {e}"));
        for s in [2f64.powi(-30), 2f64.powi(30)] {
            let scaled: Vec<DVec3> = pts.iter().map(|&p| p * s).collect();
            let hs = ConvexHull::new(&scaled).unwrap();
            check_hull(&scaled, &hs).unwrap_or_else(|e| panic!("{name} x{s:e}: {e}"));
            assert_eq!(hs.vertices, h.vertices, "{name} scaled by {s:e}");
        }
        eprintln!("{name}: {} points, {} vertices", pts.len(), h.vertices.len());
    }
}
