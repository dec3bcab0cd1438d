//! Seeded point samples of a mesh's surface, with optional scanner-like noise.
//!
//! [`sample_surface`] draws points uniformly by area (triangle chosen with probability
//! proportional to its area, then a uniform barycentric point). Every point remembers its
//! triangle and its clean position, so the ground truth of a noisy sample is the visibility of
//! the clean source point on the clean surface ([`crate::raycast::sample_ground_truth`]).
//!
//! [`Noise`] perturbs the points by a Gaussian of standard deviation `σ` (given as a fraction of
//! the bounding-box diagonal), either along the triangle's normal (a range scanner's depth
//! error) or isotropically. All draws come from [`pitsil_core::rng::uniform`] keyed by the seed
//! and the point index, so a sample is the same on every machine and thread count.
//!
//! ```
//! use pitsil_benches::mesh::Mesh;
//! use pitsil_benches::sampling::{sample_surface, Noise};
//! use pitsil_core::DVec3;
//! let square = Mesh {
//!     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
//!     triangles: vec![[0, 1, 2], [0, 2, 3]],
//! };
//! let s = sample_surface(&square, 1000, 7, Noise::Normal(0.01));
//! assert_eq!(s.points.len(), 1000);
//! // The clean points lie on the square; the noise moves them along z only.
//! assert!(s.clean.iter().all(|p| p.z == 0.0 && p.x >= 0.0 && p.x <= 1.0));
//! assert!(s.points.iter().zip(&s.clean).all(|(p, c)| p.x == c.x && p.y == c.y));
//! let rms = (s.points.iter().map(|p| p.z * p.z).sum::<f64>() / 1000.0).sqrt();
//! assert!((rms / (0.01 * 2f64.sqrt()) - 1.0).abs() < 0.1, "{rms}");
//! ```

use crate::mesh::Mesh;
use pitsil_core::rng::uniform;
use pitsil_core::DVec3;

/// Noise added to surface samples; `σ` is a fraction of the bounding-box diagonal.
///
/// ```
/// use pitsil_benches::sampling::Noise;
/// assert_eq!(Noise::Normal(0.001).sigma(), 0.001);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Noise {
    /// No noise.
    None,
    /// Gaussian along the triangle's unit normal.
    Normal(f64),
    /// Gaussian in each coordinate (isotropic).
    Isotropic(f64),
}

impl Noise {
    /// `σ` as a fraction of the diagonal (0 for [`Noise::None`]).
    ///
    /// ```
    /// use pitsil_benches::sampling::Noise;
    /// assert_eq!(Noise::None.sigma(), 0.0);
    /// assert_eq!(Noise::Isotropic(0.02).sigma(), 0.02);
    /// ```
    pub fn sigma(self) -> f64 {
        match self {
            Noise::None => 0.0,
            Noise::Normal(s) | Noise::Isotropic(s) => s,
        }
    }

    /// Short label for tables: `clean`, `normal 0.02%`, `iso 0.02%`.
    ///
    /// ```
    /// use pitsil_benches::sampling::Noise;
    /// assert_eq!(Noise::Normal(0.0002).label(), "normal 0.020%");
    /// assert_eq!(Noise::None.label(), "clean");
    /// ```
    pub fn label(self) -> String {
        match self {
            Noise::None => "clean".into(),
            Noise::Normal(s) => format!("normal {:.3}%", 100.0 * s),
            Noise::Isotropic(s) => format!("iso {:.3}%", 100.0 * s),
        }
    }
}

/// Parses `normal:S` or `iso:S` (σ as a fraction of the diagonal) for the benchmarks' `--noise`.
///
/// ```
/// use pitsil_benches::sampling::{parse_noise, Noise};
/// assert_eq!(parse_noise("iso:0.001"), Some(Noise::Isotropic(0.001)));
/// assert_eq!(parse_noise("gauss:1"), None);
/// ```
pub fn parse_noise(s: &str) -> Option<Noise> {
    let (kind, sigma) = s.split_once(':')?;
    let sigma: f64 = sigma.parse().ok()?;
    match kind {
        "normal" => Some(Noise::Normal(sigma)),
        "iso" => Some(Noise::Isotropic(sigma)),
        _ => None,
    }
}

/// The value of the benchmarks' `--noise` option (exits with status 2 when it is malformed).
///
/// ```
/// use pitsil_benches::sampling::{noise_arg, Noise};
/// assert_eq!(noise_arg(Some(&"normal:0.0002".to_string())), Noise::Normal(0.0002));
/// ```
pub fn noise_arg(arg: Option<&String>) -> Noise {
    match arg.and_then(|s| parse_noise(s)) {
        Some(n) => n,
        None => {
            eprintln!("--noise wants normal:SIGMA or iso:SIGMA, got {arg:?}");
            std::process::exit(2);
        }
    }
}

/// A surface sample: the (possibly noisy) points, their clean source points and triangles.
///
/// ```
/// let s = pitsil_benches::sampling::SurfaceSample::default();
/// assert!(s.points.is_empty() && s.clean.is_empty() && s.triangle.is_empty());
/// ```
#[derive(Clone, Debug, Default)]
pub struct SurfaceSample {
    /// The sampled points, noise included.
    pub points: Vec<DVec3>,
    /// The clean point on the surface each sample came from.
    pub clean: Vec<DVec3>,
    /// The index (into `Mesh::triangles`) of each sample's source triangle.
    pub triangle: Vec<u32>,
}

/// Uniform draws reserved per point in each of the two streams (position, noise).
const DRAWS_PER_POINT: u64 = 4;

/// Two independent standard normal deviates from two uniforms (Box–Muller).
fn gaussian_pair(u1: f64, u2: f64) -> (f64, f64) {
    let r = (-2.0 * (1.0 - u1).ln()).sqrt();
    let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
    (r * c, r * s)
}

/// `n` points sampled uniformly by area from `mesh`'s triangles, with `noise`, seeded.
///
/// A mesh without triangles of positive area gives an empty sample.
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_benches::sampling::{sample_surface, Noise};
/// use pitsil_core::DVec3;
/// let tri = Mesh { vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y], triangles: vec![[0, 1, 2]] };
/// let s = sample_surface(&tri, 500, 1, Noise::None);
/// assert!(s.points.iter().all(|p| p.z == 0.0 && p.x + p.y <= 1.0 + 1e-12));
/// assert_eq!(s.points, s.clean);
/// assert!(sample_surface(&Mesh::default(), 10, 1, Noise::None).points.is_empty());
/// ```
pub fn sample_surface(mesh: &Mesh, n: usize, seed: u64, noise: Noise) -> SurfaceSample {
    let corners = |t: &[u32; 3]| t.map(|i| mesh.vertices[i as usize]);
    let mut cumulative = Vec::with_capacity(mesh.triangles.len());
    let mut total = 0.0;
    for t in &mesh.triangles {
        let [a, b, c] = corners(t);
        total += 0.5 * (b - a).cross(c - a).length();
        cumulative.push(total);
    }
    let mut out = SurfaceSample::default();
    if total.is_nan() || total <= 0.0 {
        return out;
    }
    let (lo, hi) = mesh.bbox();
    let sigma = noise.sigma() * (hi - lo).length();
    out.points.reserve(n);
    out.clean.reserve(n);
    out.triangle.reserve(n);
    // A second, independent seed for the noise draws.
    let noise_seed = seed ^ 0x6e6f_6973_655f_7365;
    for i in 0..n as u64 {
        let d = |k: u64| uniform(seed, DRAWS_PER_POINT * i + k);
        let target = d(0) * total;
        let t = cumulative
            .partition_point(|&c| c <= target)
            .min(cumulative.len() - 1);
        let [a, b, c] = corners(&mesh.triangles[t]);
        // Uniform barycentric point: fold the unit square onto the triangle.
        let (mut u, mut v) = (d(1), d(2));
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let p = a + (b - a) * u + (c - a) * v;
        let e = |k: u64| uniform(noise_seed, DRAWS_PER_POINT * i + k);
        let offset = match noise {
            Noise::None => DVec3::ZERO,
            Noise::Normal(_) => {
                (b - a).cross(c - a).normalize_or_zero() * (sigma * gaussian_pair(e(0), e(1)).0)
            }
            Noise::Isotropic(_) => {
                let (g0, g1) = gaussian_pair(e(0), e(1));
                let (g2, _) = gaussian_pair(e(2), e(3));
                DVec3::new(g0, g1, g2) * sigma
            }
        };
        out.points.push(p + offset);
        out.clean.push(p);
        out.triangle.push(t as u32);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Mesh {
        Mesh {
            vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn seeded_and_area_weighted() {
        let m = Mesh {
            vertices: vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::Y,
                DVec3::new(3.0, 0.0, 0.0),
                DVec3::new(0.0, 3.0, 0.0),
            ],
            // Areas 0.5 and 4.5 (the triangles overlap; sampling only weighs them by area).
            triangles: vec![[0, 1, 2], [0, 3, 4]],
        };
        let s = sample_surface(&m, 20_000, 3, Noise::None);
        let first = s.triangle.iter().filter(|&&t| t == 0).count() as f64 / 20_000.0;
        assert!((first - 0.5 / 5.0).abs() < 0.01, "{first}");
        let again = sample_surface(&m, 20_000, 3, Noise::None);
        assert_eq!(s.points, again.points);
        assert_ne!(s.points, sample_surface(&m, 20_000, 4, Noise::None).points);
    }

    #[test]
    fn isotropic_noise_has_the_asked_sigma() {
        let m = square();
        let diag = 2f64.sqrt();
        let s = sample_surface(&m, 40_000, 1, Noise::Isotropic(0.01));
        for axis in 0..3 {
            let var = s
                .points
                .iter()
                .zip(&s.clean)
                .map(|(p, c)| (p[axis] - c[axis]).powi(2))
                .sum::<f64>()
                / 40_000.0;
            assert!(
                (var.sqrt() / (0.01 * diag) - 1.0).abs() < 0.05,
                "axis {axis}: {var}"
            );
        }
        assert!(sample_surface(&Mesh::default(), 10, 1, Noise::None)
            .points
            .is_empty());
    }
}
