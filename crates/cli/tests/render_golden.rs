//! Golden-image tests of the renderer: a deterministic synthetic cloud rendered from a fixed
//! eye is compared pixel by pixel with PNGs in `tests/golden/`.
//!
//! Regenerate the goldens with `PITSIL_BLESS=1 cargo test -p pitsil --test render_golden`
//! (and look at them before committing).

use std::path::{Path, PathBuf};

mod common;

use common::{check_golden, Tolerance};
use pitsil::render::{render_panels, render_points, write_png, Camera, Image, RenderOptions};
use pitsil_core::DVec3;

/// The core's SplitMix64: a tiny deterministic generator, so the cloud never changes.
use pitsil_core::rng::SplitMix64 as SplitMix;

const EYE: DVec3 = DVec3::new(1.2, 1.6, 3.4);

/// 20,000 points on a unit sphere with six round dents, uniform on the sphere's directions.
fn dented_sphere() -> Vec<DVec3> {
    let dents = [
        (DVec3::new(0.3, 0.4, 0.87), 0.30, 0.35),
        (DVec3::new(-0.6, 0.1, 0.79), 0.22, 0.25),
        (DVec3::new(0.7, -0.5, 0.5), 0.25, 0.30),
        (DVec3::new(0.0, 0.95, 0.3), 0.20, 0.30),
        (DVec3::new(-0.2, -0.7, 0.68), 0.18, 0.20),
        (DVec3::new(0.9, 0.3, -0.3), 0.28, 0.35),
    ];
    let mut rng = SplitMix(2013);
    (0..20_000)
        .map(|_| {
            let z = 2.0 * rng.next_f64() - 1.0;
            let phi = std::f64::consts::TAU * rng.next_f64();
            let s = (1.0 - z * z).sqrt();
            let dir = DVec3::new(s * phi.cos(), s * phi.sin(), z);
            let depth: f64 = dents
                .iter()
                .map(|&(c, size, depth)| {
                    let d2 = (dir - c.normalize()).length_squared();
                    depth * (-d2 / (size * size)).exp()
                })
                .sum();
            dir * (1.0 - depth)
        })
        .collect()
}

/// The points whose outward direction faces the eye: a cheap, deterministic stand-in for
/// a visibility operator.
fn facing(points: &[DVec3]) -> Vec<DVec3> {
    points
        .iter()
        .copied()
        .filter(|&p| p.normalize().dot(EYE - p) > 0.0)
        .collect()
}

fn golden_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("golden")
        .join(name)
}

/// Compares with the golden `name`. The cloud comes from `sin`, `cos` and `exp`, whose last
/// bit may differ between platforms' maths libraries, so a handful of dots may move by a
/// fraction of a pixel: fewer than 0.1% of the pixels may differ by more than 2.
fn check(name: &str, img: &Image) {
    let tolerance = Tolerance::Pixels {
        max_diff: 2,
        per_mille: 1,
    };
    check_golden(&golden_path(name), img, tolerance);
}

#[test]
fn synthetic_dented_sphere_matches_golden() {
    let cloud = dented_sphere();
    let visible = facing(&cloud);
    let opts = RenderOptions {
        width: 256,
        height: 256,
        ..RenderOptions::default()
    };
    let camera = Camera::look_at(EYE, DVec3::ZERO, &cloud, &opts);
    let img = render_points(&visible, &camera, &opts);
    // Sanity before comparing: something drawn, mostly white, dark where dots pile up.
    let dark = img.rgb.chunks(3).filter(|p| p[0] < 128).count();
    assert!(dark > 2_000 && dark < 40_000, "{dark} dark pixels");
    assert_eq!(img.pixel(0, 0), [255; 3]);
    check("render_synthetic.png", &img);
}

#[test]
fn synthetic_panels_match_golden() {
    let cloud = dented_sphere();
    let visible = facing(&cloud);
    let every_4th: Vec<DVec3> = visible.iter().copied().step_by(4).collect();
    let opts = RenderOptions {
        width: 192,
        height: 192,
        ..RenderOptions::default()
    };
    let camera = Camera::look_at(EYE, DVec3::ZERO, &cloud, &opts);
    let panels = vec![
        (format!("input: {} pts", cloud.len()), &cloud[..]),
        (format!("visible: {}", visible.len()), &visible[..]),
        ("every 4th (25%)".to_string(), &every_4th[..]),
    ];
    let img = render_panels(&panels, &camera, &opts);
    assert_eq!(img.width, 3 * 192);
    assert!(img.height > 192);
    check("render_panels_synthetic.png", &img);
}

#[test]
#[ignore = "writes a font sheet for a look"]
fn font_sheet() {
    let lines = [
        "ABCDEFGHIJKLMNOPQRSTUVWXYZ",
        "abcdefghijklmnopqrstuvwxyz",
        "0123456789 ,:;./()[]-+=%*_!'?γ×",
    ];
    let opts = RenderOptions {
        width: 700,
        height: 4,
        ..RenderOptions::default()
    };
    let camera = Camera::look_at(EYE, DVec3::ZERO, &[], &opts);
    for (i, line) in lines.iter().enumerate() {
        let img = render_panels(&[(line.to_string(), &[][..])], &camera, &opts);
        let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("font_sheet_{i}.png"));
        write_png(&path, &img).unwrap();
    }
}
