//! Criterion benches of the hull and the cascade: `cargo bench -p pitsil-benches`.
//! The qhull comparison lives in `benches/scripts/compare_hull.py` (same inputs, same run).
use criterion::{criterion_group, criterion_main, Criterion};
use pitsil_core::hull::HullBuilder;
use pitsil_core::{reduce, DVec3, ReduceOptions};
use std::hint::black_box;

fn hulls(c: &mut Criterion) {
    let mut g = c.benchmark_group("hull");
    g.sample_size(10);
    let inputs = [
        ("thin_shell_500k", pitsil_benches::thin_shell(500_000, 1)),
        ("sphere_1m", pitsil_benches::sphere(1_000_000, 2)),
        ("cube_1m", pitsil_benches::cube(1_000_000, 3)),
    ];
    let mut b = HullBuilder::new();
    for (name, pts) in &inputs {
        g.bench_function(*name, |bench| {
            bench.iter(|| black_box(b.vertices(black_box(pts)).unwrap().len()))
        });
    }
    g.finish();
}

fn cascade(c: &mut Criterion) {
    let mut g = c.benchmark_group("reduce");
    g.sample_size(10);
    let pts: Vec<DVec3> = pitsil_benches::sphere(200_000, 4)
        .into_iter()
        .map(|u| u * (1.0 + 0.05 * (7.0 * u.x).sin() * (5.0 * u.y).cos()))
        .collect();
    let eye = DVec3::new(0.3, 0.2, 4.0);
    for (name, parallel) in [
        ("bumpy_sphere_200k_parallel", true),
        ("bumpy_sphere_200k_sequential", false),
    ] {
        let o = ReduceOptions::default().with_parallel(parallel);
        g.bench_function(name, |bench| {
            bench.iter(|| black_box(reduce(&pts, eye, &o).unwrap().selected_indices.len()))
        });
    }
    g.finish();
}

#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, hulls, cascade);
}
criterion_main!(group::benches);
