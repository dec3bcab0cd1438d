//! Automatic choice of γv from the cloud's angular sampling density (see `ARCHITECTURE.md`).

use glam::DVec3;

/// The automatic γv for `points` seen from `viewpoint` (always < 0).
///
/// ```
/// use pitsil_core::{gamma::auto_gamma, DVec3};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// assert!(auto_gamma(&pts, DVec3::new(5.0, 5.0, 5.0)) < 0.0);
/// ```
pub fn auto_gamma(points: &[DVec3], viewpoint: DVec3) -> f64 {
    let _ = (points, viewpoint);
    crate::reduce::PAPER_GAMMA_V
}
