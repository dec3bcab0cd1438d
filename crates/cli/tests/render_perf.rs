//! Rendering speed: one million points on a 1024x1024 image.
//!
//! Ignored by default (timing depends on the machine); run with
//! `cargo test --release -p pitsil --test render_perf -- --ignored --nocapture`.
//! Set `PITSIL_RENDER_PREVIEW=DIR` to also write the rendered images to `DIR` for a look.

use std::time::Instant;

use pitsil::render::{render_panels, render_points, write_png, Camera, RenderOptions};
use pitsil_core::DVec3;

/// A bumpy torus sampled at `n` pseudo-random points (the core's SplitMix64, fixed seed).
fn bumpy_torus(n: usize) -> Vec<DVec3> {
    let mut rng = pitsil_core::rng::SplitMix64(0x2545_F491_4F6C_DD1D);
    let mut next = move || rng.next_f64();
    (0..n)
        .map(|_| {
            let u = std::f64::consts::TAU * next();
            let v = std::f64::consts::TAU * next();
            let r = 0.35 * (1.0 + 0.15 * (5.0 * u).sin() * (3.0 * v).cos());
            let ring = 1.0 + r * v.cos();
            DVec3::new(ring * u.cos(), r * v.sin(), ring * u.sin())
        })
        .collect()
}

#[test]
#[ignore = "timing; run with --release -- --ignored --nocapture"]
fn one_million_points() {
    let cloud = bumpy_torus(1_000_000);
    let opts = RenderOptions::default();
    let eye = DVec3::new(0.5, 2.2, 3.0);
    let camera = Camera::look_at(eye, DVec3::ZERO, &cloud, &opts);
    let mut best = f64::INFINITY;
    let mut img = None;
    for _ in 0..3 {
        let t = Instant::now();
        img = Some(render_points(&cloud, &camera, &opts));
        best = best.min(t.elapsed().as_secs_f64());
    }
    let img = img.unwrap();
    eprintln!("1M points on 1024x1024: best of 3 {:.1} ms", best * 1e3);
    assert!(img.rgb.chunks(3).any(|p| p[0] < 128));

    let front: Vec<DVec3> = cloud.iter().copied().filter(|p| p.y > 0.0).step_by(40).collect();
    let sparse: Vec<DVec3> = front.iter().copied().step_by(4).collect();
    let panels = vec![
        ("input: 1,000,000 points".to_string(), &cloud[..]),
        (format!("upper half / 40: {} points", front.len()), &front[..]),
        (format!("every 4th: {} points", sparse.len()), &sparse[..]),
    ];
    let t = Instant::now();
    let fig = render_panels(&panels, &camera, &opts);
    eprintln!("3 panels of 1024x1024: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    if let Ok(dir) = std::env::var("PITSIL_RENDER_PREVIEW") {
        let dir = std::path::Path::new(&dir);
        write_png(&dir.join("torus_1m.png"), &img).unwrap();
        write_png(&dir.join("torus_panels.png"), &fig).unwrap();
    }
}
