//! Time per view of consecutive viewpoints 2° apart: `reduce` from scratch against a
//! [`CloudReducer`] that keeps what it can between views (distinct points, buffers, workspaces).
//!
//! `cargo run --release -p pitsil-core --example view_reuse -- CLOUD.ply [VIEWS]` where
//! `CLOUD.ply` is a binary little-endian PLY of `double x, y, z` only (as
//! `benches/scripts/compare_reduce.py` writes it). Runs alternate between the two, and the
//! medians are printed; every reducer result is checked equal to `reduce`'s.

use pitsil_core::reduce::CloudReducer;
use pitsil_core::{DVec3, ReduceOptions};
use std::time::Instant;

fn read_xyz_ply(path: &str) -> Vec<DVec3> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let end = b"end_header\n";
    let start = bytes
        .windows(end.len())
        .position(|w| w == end)
        .unwrap_or_else(|| panic!("{path}: no PLY header"))
        + end.len();
    bytes[start..]
        .chunks_exact(24)
        .map(|c| {
            let f = |k: usize| f64::from_le_bytes(c[8 * k..8 * k + 8].try_into().unwrap_or_default());
            DVec3::new(f(0), f(1), f(2))
        })
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).expect("usage: view_reuse CLOUD.ply [VIEWS]");
    let views: usize = args.get(2).and_then(|v| v.parse().ok()).unwrap_or(10);
    let pts = read_xyz_ply(path);
    let (lo, hi) = pts
        .iter()
        .fold((pts[0], pts[0]), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let (centre, dist) = ((lo + hi) * 0.5, 1.5 * (hi - lo).length());
    let o = ReduceOptions::paper().with_sil_levels(pitsil_core::reduce::PAPER_PIT_LEVELS.to_vec());
    let mut reducer = CloudReducer::new(&pts);
    let (mut fresh, mut kept) = (Vec::new(), Vec::new());
    for k in 0..views {
        let a = (2.0 * k as f64).to_radians();
        let eye = centre + DVec3::new(a.sin(), 0.0, a.cos()) * dist;
        let t = Instant::now();
        let r = pitsil_core::reduce(&pts, eye, &o).expect("reduce");
        fresh.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let s = reducer.reduce(eye, &o).expect("reducer");
        kept.push(t.elapsed().as_secs_f64());
        assert_eq!(r, s, "view {k}: the reducer differs from reduce");
    }
    let (f, s) = (median(fresh), median(kept));
    println!(
        "{} points, {views} views 2 degrees apart: reduce {:.1} ms per view, CloudReducer {:.1} ms per view ({:.2}x)",
        pts.len(),
        f * 1e3,
        s * 1e3,
        f / s
    );
}
