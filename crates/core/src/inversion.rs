//! Point inversions about a viewpoint (paper Eq. 1 and Katz 2007's spherical flipping).
//!
//! Both maps move the viewpoint `C` to the origin and keep each point on its ray from `C`;
//! they differ only in the new distance from `C`:
//!
//! * [`Inversion::Exponential`]: `F_γ(p) = (p−C)·‖p−C‖^(γ−1)`, so the new distance is `‖p−C‖^γ`.
//!   `γ < 0` gives HPR, `0 < γ < 1` gives TPO.
//! * [`Inversion::SphericalFlip`]: `p + 2(R−‖p‖)·p/‖p‖` (with `p` relative to `C`), new distance
//!   `2R − ‖p−C‖`: what Open3D's `hidden_point_removal` and CloudCompare use.
//!
//! Norms are computed with power-of-two rescaling, so coordinates from 1e−300 to 1e300 neither
//! overflow nor underflow, and `F(C) = C` (the origin after translation).

use glam::DVec3;

/// How points are mapped before the hull is taken.
///
/// ```
/// use pitsil_core::{inversion::invert_point, DVec3, Inversion};
/// let (p, c) = (DVec3::new(0.0, 0.0, 4.0), DVec3::ZERO);
/// // Exponential: F(p) = p·‖p‖^(γ−1), so the image's length is ‖p‖^γ.
/// let e = invert_point(p, c, Inversion::Exponential { gamma: -0.5 });
/// assert!((e.length() - 0.5).abs() < 1e-12);
/// // Spherical flipping about a sphere of radius 10: p + 2(R − ‖p‖)p/‖p‖.
/// let f = invert_point(p, c, Inversion::SphericalFlip { radius: 10.0 });
/// assert!((f.z - 16.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Inversion {
    /// The paper's exponential inversion with exponent `gamma`.
    Exponential {
        /// `γ < 0` for HPR, `0 < γ < 1` for TPO.
        gamma: f64,
    },
    /// Katz 2007 spherical flipping about a sphere of this radius centred at the viewpoint.
    SphericalFlip {
        /// Flipping radius `R > 0`; Katz 2007 requires it to exceed every distance to `C`.
        radius: f64,
    },
}

/// Euclidean norm of `v` without spurious overflow or underflow.
///
/// ```
/// use pitsil_core::{inversion::robust_norm, DVec3};
/// assert!((robust_norm(DVec3::new(3e300, 4e300, 0.0)) / 5e300 - 1.0).abs() < 1e-15);
/// assert!((robust_norm(DVec3::new(3e-300, 4e-300, 0.0)) / 5e-300 - 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn robust_norm(v: DVec3) -> f64 {
    let m = v.x.abs().max(v.y.abs()).max(v.z.abs());
    if (1e-140..=1e140).contains(&m) || m == 0.0 {
        return v.length();
    }
    if !m.is_finite() {
        return m;
    }
    // Scale by a power of two (exact) so the largest component is near 1, in two steps so that
    // neither factor overflows (m may be subnormal).
    let e = m.log2().floor() as i32;
    let (s1, s2) = (2f64.powi(-e / 2), 2f64.powi(-e - (-e / 2)));
    (v * s1 * s2).length() / s1 / s2
}

/// Image of one point under `inversion` about `center`.
///
/// ```
/// use pitsil_core::{inversion::invert_point, DVec3, Inversion};
/// let q = invert_point(DVec3::new(4.0, 0.0, 0.0), DVec3::ZERO, Inversion::Exponential { gamma: 0.5 });
/// assert!((q.x - 2.0).abs() < 1e-15);
/// let f = invert_point(DVec3::new(1.0, 0.0, 0.0), DVec3::ZERO, Inversion::SphericalFlip { radius: 10.0 });
/// assert_eq!(f.x, 19.0);
/// ```
#[inline]
pub fn invert_point(p: DVec3, center: DVec3, inversion: Inversion) -> DVec3 {
    match inversion {
        Inversion::Exponential { gamma } => LogPolar::of(p, center).image(gamma),
        Inversion::SphericalFlip { radius } => {
            let d = p - center;
            let r = robust_norm(d);
            if r == 0.0 {
                return DVec3::ZERO;
            }
            // Unit direction, computed from the rescaled vector so that tiny or huge d stay accurate.
            (d / r) * (2.0 * radius - r)
        }
    }
}

/// A point as seen from a centre: the unit direction of `p − C` and the logarithm of its
/// length, the parts of the exponential inversion that do not depend on γ. Computed once, they
/// give the image for every γ ([`LogPolar::image`]) exactly as [`invert_point`] does.
///
/// ```
/// use pitsil_core::{inversion::LogPolar, DVec3};
/// let lp = LogPolar::of(DVec3::new(0.0, 3.0, 4.0), DVec3::ZERO);
/// assert!((lp.dir - DVec3::new(0.0, 0.6, 0.8)).length() < 1e-15);
/// assert!((lp.ln_r - 5f64.ln()).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct LogPolar {
    /// Unit direction from the centre (zero for the centre itself).
    pub dir: DVec3,
    /// `ln ‖p − C‖` (zero for the centre itself).
    pub ln_r: f64,
}

impl LogPolar {
    /// `p` seen from `center`.
    ///
    /// ```
    /// use pitsil_core::{inversion::{invert_point, LogPolar}, DVec3, Inversion};
    /// let (p, c) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(0.5, 0.0, -1.0));
    /// let inv = Inversion::Exponential { gamma: -1e-3 };
    /// assert_eq!(LogPolar::of(p, c).image(-1e-3), invert_point(p, c, inv));
    /// assert_eq!(LogPolar::of(c, c).image(-1e-3), DVec3::ZERO);
    /// ```
    #[inline]
    pub fn of(p: DVec3, center: DVec3) -> Self {
        let d = p - center;
        let r = robust_norm(d);
        if r == 0.0 {
            return LogPolar::default();
        }
        // Unit direction, computed from the rescaled vector so that tiny or huge d stay accurate.
        LogPolar {
            dir: d / r,
            ln_r: r.ln(),
        }
    }

    /// The image `u·r^γ` under the exponential inversion with exponent `gamma`, with `r^γ`
    /// computed as `exp(γ ln r)` (no intermediate overflow for any finite `r`).
    ///
    /// ```
    /// use pitsil_core::{inversion::LogPolar, DVec3};
    /// let q = LogPolar::of(DVec3::new(0.0, 4.0, 0.0), DVec3::ZERO).image(0.5);
    /// assert!((q.y - 2.0).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn image(self, gamma: f64) -> DVec3 {
        self.dir * (gamma * self.ln_r).exp()
    }
}

/// Points gathered at a time by [`log_polar_of_indices`].
const GATHER_BLOCK: usize = 256;

/// `out[k] = LogPolar::of(points[indices[k]], center)` for every `k` below the shorter of `out`
/// and `indices` (an index past the end of `points` gives the centre's ray, zero). When the
/// indices jump all over the input (a direction order), the points of each block of 256 are first
/// gathered by a loop of loads alone, which keeps many requests to memory in flight, where a loop
/// with the logarithm in it waits for one point at a time.
///
/// ```
/// use pitsil_core::{inversion::{log_polar_of_indices, LogPolar}, DVec3};
/// let pts = [DVec3::X, DVec3::new(0.0, 3.0, 0.0), DVec3::Z];
/// let mut out = [LogPolar::default(); 2];
/// log_polar_of_indices(&pts, &[1, 0], DVec3::ZERO, &mut out);
/// assert_eq!(out, [LogPolar::of(pts[1], DVec3::ZERO), LogPolar::of(pts[0], DVec3::ZERO)]);
/// log_polar_of_indices(&pts, &[7], DVec3::ZERO, &mut out);
/// assert_eq!(out[0], LogPolar::default());
/// ```
pub fn log_polar_of_indices(points: &[DVec3], indices: &[u32], center: DVec3, out: &mut [LogPolar]) {
    let mut block = [DVec3::ZERO; GATHER_BLOCK];
    for (out, indices) in out.chunks_mut(GATHER_BLOCK).zip(indices.chunks(GATHER_BLOCK)) {
        for (q, &i) in block.iter_mut().zip(indices) {
            *q = points.get(i as usize).copied().unwrap_or(center);
        }
        for (r, &p) in out.iter_mut().zip(&block) {
            *r = LogPolar::of(p, center);
        }
    }
}

/// Maps every point of `points` about `center`, writing the images to `out` (cleared first).
///
/// ```
/// use pitsil_core::{inversion::invert_all, DVec3, Inversion};
/// let mut out = Vec::new();
/// invert_all(&[DVec3::new(0.0, 2.0, 0.0)], DVec3::ZERO, Inversion::Exponential { gamma: -1.0 }, &mut out);
/// assert!((out[0].y - 0.5).abs() < 1e-15);
/// ```
pub fn invert_all(points: &[DVec3], center: DVec3, inversion: Inversion, out: &mut Vec<DVec3>) {
    out.clear();
    out.reserve(points.len());
    out.extend(points.iter().map(|&p| invert_point(p, center, inversion)));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norms_at_extremes() {
        for &s in &[1e-300, 1e-200, 1e-150, 1.0, 1e150, 1e200, 1e300] {
            let v = DVec3::new(3.0 * s, 0.0, 4.0 * s);
            let n = robust_norm(v);
            assert!((n / (5.0 * s) - 1.0).abs() < 4e-16, "{s}: {n}");
        }
    }

    #[test]
    fn exponential_keeps_direction_and_maps_radius() {
        for &s in &[1e-300, 1e-9, 1.0, 1e9, 1e300] {
            // Scene and viewpoint at the same scale (a tiny offset from a unit viewpoint would round away).
            let c = DVec3::new(1.0, -2.0, 0.5) * s;
            let p = c + DVec3::new(s, 2.0 * s, -2.0 * s);
            let q = invert_point(p, c, Inversion::Exponential { gamma: -1e-5 });
            let r = 3.0 * s;
            let expect = (-1e-5 * r.ln()).exp();
            assert!((q.length() / expect - 1.0).abs() < 1e-14, "{s}");
            assert!((q.normalize() - DVec3::new(1.0, 2.0, -2.0) / 3.0).length() < 1e-14);
        }
        let c = DVec3::new(1.0, -2.0, 0.5);
        assert_eq!(
            invert_point(c, c, Inversion::Exponential { gamma: -1e-5 }),
            DVec3::ZERO
        );
    }
}
