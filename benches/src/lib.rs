//! Deterministic inputs shared by the criterion benches and the comparison scripts.
//!
//! ```
//! let pts = pitsil_benches::thin_shell(1000, 1);
//! assert_eq!(pts.len(), 1001);
//! ```

pub mod accuracy;
pub mod mesh;
pub mod raycast;
pub mod sampling;

use pitsil_core::inversion::{invert_point, Inversion};
use pitsil_core::DVec3;

use pitsil_core::rng::SplitMix64;

/// `n` points uniform in `[1,3]^3` inverted with γ = −1e−5 about the origin, plus the origin.
pub fn thin_shell(n: usize, seed: u64) -> Vec<DVec3> {
    let mut r = SplitMix64(seed);
    let mut v: Vec<DVec3> = (0..n)
        .map(|_| {
            let p = DVec3::new(
                1.0 + 2.0 * r.next_f64(),
                1.0 + 2.0 * r.next_f64(),
                1.0 + 2.0 * r.next_f64(),
            );
            invert_point(p, DVec3::ZERO, Inversion::Exponential { gamma: -1e-5 })
        })
        .collect();
    v.push(DVec3::ZERO);
    v
}

/// `n` points uniform on the unit sphere.
pub fn sphere(n: usize, seed: u64) -> Vec<DVec3> {
    let mut r = SplitMix64(seed);
    (0..n)
        .map(|_| loop {
            let v = DVec3::new(
                2.0 * r.next_f64() - 1.0,
                2.0 * r.next_f64() - 1.0,
                2.0 * r.next_f64() - 1.0,
            );
            let l = v.length_squared();
            if l > 1e-6 && l <= 1.0 {
                break v / l.sqrt();
            }
        })
        .collect()
}

/// `n` points uniform in the cube `[-1, 1]^3`.
pub fn cube(n: usize, seed: u64) -> Vec<DVec3> {
    let mut r = SplitMix64(seed);
    (0..n)
        .map(|_| {
            DVec3::new(
                2.0 * r.next_f64() - 1.0,
                2.0 * r.next_f64() - 1.0,
                2.0 * r.next_f64() - 1.0,
            )
        })
        .collect()
}
