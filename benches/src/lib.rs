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
pub mod thickness;

use pitsil_core::inversion::{invert_point, Inversion};
use pitsil_core::DVec3;

use pitsil_core::rng::SplitMix64;

/// `n` points uniform in `[1,3]^3` inverted with γ = −1e−5 about the origin, plus the origin.
///
/// ```
/// let pts = pitsil_benches::thin_shell(100, 3);
/// // The last point is the origin, the others are inverted into a shell near radius 1.
/// assert_eq!(pts[100], pitsil_core::DVec3::ZERO);
/// assert!(pts[..100].iter().all(|p| (p.length() - 1.0).abs() < 1e-4));
/// ```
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
///
/// ```
/// let pts = pitsil_benches::sphere(100, 1);
/// assert!(pts.iter().all(|p| (p.length() - 1.0).abs() < 1e-12));
/// ```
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
///
/// ```
/// let pts = pitsil_benches::cube(100, 1);
/// assert!(pts.iter().all(|p| p.abs().max_element() <= 1.0));
/// ```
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
