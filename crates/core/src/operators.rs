//! The two visibility operators of Katz & Tal, built on one convex hull.
//!
//! * HPR (hidden point removal, Katz 2007 / paper Eq. 2): the points whose images under a
//!   γ < 0 inversion (or spherical flipping) are vertices of `conv(F(P) ∪ {C})` are visible from `C`.
//! * TPO (target point occlusion, paper Eq. 3): the same hull with `0 < γ < 1`; its vertices are
//!   the points that occlude `C` from observers at infinity.
//!
//! A point equal to `C` is never selected. Results are indices in input order, ascending.

use crate::gamma::GammaField;
use crate::hull::{direction_order, HullBuilder, HullError, ScanBlocks};
use crate::inversion::{invert_point, Inversion, LogPolar};
use glam::DVec3;
use std::fmt;

/// Why an operator could not run.
///
/// ```
/// use pitsil_core::{hpr, tpo, DVec3, HullError, Inversion, OperatorError};
/// let pts = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// assert!(matches!(tpo(&pts, DVec3::ZERO, 1.5), Err(OperatorError::BadParameter(_))));
/// let bad_view = DVec3::splat(f64::NAN);
/// assert_eq!(hpr(&pts, bad_view, Inversion::Exponential { gamma: -0.1 }), Err(OperatorError::NonFiniteViewpoint));
/// let line = [DVec3::X, 2.0 * DVec3::X, 3.0 * DVec3::X, 4.0 * DVec3::X];
/// let e = hpr(&line, DVec3::new(0.0, 0.0, 5.0), Inversion::Exponential { gamma: -0.1 }).unwrap_err();
/// assert!(matches!(e, OperatorError::Hull(HullError::Coplanar | HullError::Collinear)), "{e:?}");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum OperatorError {
    /// The parameter is outside its range (the message says which and why).
    BadParameter(String),
    /// The viewpoint has a NaN or infinite coordinate.
    NonFiniteViewpoint,
    /// The hull of the mapped points could not be built (degenerate or non-finite input).
    Hull(HullError),
    /// The image of this (finite) point is not finite: with this γ (or radius) its mapped
    /// distance from the viewpoint overflows f64.
    ImageOutOfRange {
        /// Index of the point in the operator's input.
        index: usize,
    },
}

impl fmt::Display for OperatorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OperatorError::BadParameter(m) => write!(f, "{m}"),
            OperatorError::ImageOutOfRange { index } => write!(
                f,
                "the image of point {index} overflows (it is so close to the viewpoint that \
                 r^γ exceeds f64; use a γ closer to 0)"
            ),
            OperatorError::NonFiniteViewpoint => write!(f, "the viewpoint has a non-finite coordinate"),
            OperatorError::Hull(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for OperatorError {}

impl From<HullError> for OperatorError {
    fn from(e: HullError) -> Self {
        OperatorError::Hull(e)
    }
}

/// Checks an inversion for HPR: exponential with `γ < 0`, or spherical flipping with `R > 0`.
pub(crate) fn check_hpr(inversion: Inversion) -> Result<(), OperatorError> {
    match inversion {
        Inversion::Exponential { gamma } if gamma < 0.0 && gamma.is_finite() => Ok(()),
        Inversion::Exponential { gamma } => Err(OperatorError::BadParameter(format!(
            "HPR needs gamma < 0 (finite), got {gamma}"
        ))),
        Inversion::SphericalFlip { radius } if radius > 0.0 && radius.is_finite() => Ok(()),
        Inversion::SphericalFlip { radius } => Err(OperatorError::BadParameter(format!(
            "spherical flipping needs a finite radius > 0, got {radius}"
        ))),
    }
}

/// Checks a TPO exponent: `0 < γ < 1`.
pub(crate) fn check_tpo(gamma: f64) -> Result<(), OperatorError> {
    if gamma > 0.0 && gamma < 1.0 {
        Ok(())
    } else {
        Err(OperatorError::BadParameter(format!(
            "TPO needs 0 < gamma < 1, got {gamma}"
        )))
    }
}

/// Reusable buffers for running operators many times (the cascade runs seven hulls).
///
/// ```
/// use pitsil_core::{hpr, operators::OperatorContext, DVec3, Inversion};
/// let pts: Vec<DVec3> = (0..800)
///     .map(|i| {
///         let t = i as f64 * 2.399963;
///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 800.0;
///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
///         DVec3::new(r * t.cos(), r * t.sin(), z)
///     })
///     .collect();
/// let mut ctx = OperatorContext::new();
/// let c = DVec3::new(0.0, 0.0, 4.0);
/// for gamma in [-1e-2, -1e-3] {
///     let inv = Inversion::Exponential { gamma };
///     assert_eq!(ctx.hull_of_images(&pts, c, inv).unwrap(), hpr(&pts, c, inv).unwrap());
/// }
/// ```
#[derive(Default)]
pub struct OperatorContext {
    images: Vec<DVec3>,
    builder: HullBuilder,
}

impl OperatorContext {
    /// A context with empty buffers.
    ///
    /// ```
    /// let _ctx = pitsil_core::operators::OperatorContext::new();
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Makes this context's hulls check `token` (see [`HullBuilder::set_cancel`]): an operator
    /// then fails with [`OperatorError::Hull`]`(`[`HullError::Cancelled`]`)` once it is cancelled;
    /// `None` stops checking.
    ///
    /// ```
    /// use pitsil_core::{cancel::CancelToken, operators::OperatorContext, DVec3, HullError};
    /// use pitsil_core::{Inversion, OperatorError};
    /// let pts: Vec<DVec3> = (0..100)
    ///     .map(|i| { let t = i as f64; DVec3::new(t.cos(), t.sin(), (i % 5) as f64) })
    ///     .collect();
    /// let (c, inv) = (DVec3::new(0.0, 0.0, 9.0), Inversion::Exponential { gamma: -0.1 });
    /// let mut ctx = OperatorContext::new();
    /// let token = CancelToken::new();
    /// ctx.set_cancel(Some(token.clone()));
    /// token.cancel();
    /// assert_eq!(ctx.hull_of_images(&pts, c, inv), Err(OperatorError::Hull(HullError::Cancelled)));
    /// ctx.set_cancel(None);
    /// assert!(ctx.hull_of_images(&pts, c, inv).is_ok());
    /// ```
    pub fn set_cancel(&mut self, token: Option<crate::cancel::CancelToken>) {
        self.builder.set_cancel(token);
    }

    /// Indices (into `points`, ascending) of the points whose images under `inversion` about
    /// `center` are vertices of `conv(F(P) ∪ {C})`. No parameter checks: see [`hpr`] and [`tpo`].
    ///
    /// ```
    /// use pitsil_core::{operators::OperatorContext, DVec3, Inversion};
    /// let pts: Vec<DVec3> = (0..8)
    ///     .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
    ///     .collect();
    /// let mut ctx = OperatorContext::new();
    /// let v = ctx.hull_of_images(&pts, DVec3::new(0.5, 0.5, -9.0), Inversion::Exponential { gamma: -1e-2 }).unwrap();
    /// assert_eq!(v, vec![0, 1, 2, 3]);
    /// ```
    pub fn hull_of_images(
        &mut self,
        points: &[DVec3],
        center: DVec3,
        inversion: Inversion,
    ) -> Result<Vec<u32>, OperatorError> {
        if !center.is_finite() {
            return Err(OperatorError::NonFiniteViewpoint);
        }
        let order = direction_order(points, center);
        self.hull_of_images_ordered(points, center, inversion, Some(&order))
    }

    /// [`OperatorContext::hull_of_images`] of the points `order` selects (all points when
    /// `None`), taken in that order, which should be coherent in space: points sorted by
    /// [`crate::hull::direction_order`] about `center` suit every inversion about `center`, since
    /// inversions keep directions. Indices into `points`, ascending; the same set whatever the
    /// order. An error names the lowest offending point.
    ///
    /// ```
    /// use pitsil_core::{hull::direction_order, operators::OperatorContext, DVec3, Inversion};
    /// let pts: Vec<DVec3> = (0..200)
    ///     .map(|i| { let t = i as f64 * 0.7; DVec3::new(t.cos(), t.sin(), (i % 7) as f64 * 0.1) })
    ///     .collect();
    /// let c = DVec3::new(0.0, 0.0, 3.0);
    /// let inv = Inversion::Exponential { gamma: -0.01 };
    /// let mut ctx = OperatorContext::new();
    /// let order = direction_order(&pts, c);
    /// let a = ctx.hull_of_images_ordered(&pts, c, inv, Some(&order)).unwrap();
    /// assert_eq!(a, ctx.hull_of_images(&pts, c, inv).unwrap());
    /// ```
    pub fn hull_of_images_ordered(
        &mut self,
        points: &[DVec3],
        center: DVec3,
        inversion: Inversion,
        order: Option<&[u32]>,
    ) -> Result<Vec<u32>, OperatorError> {
        if !center.is_finite() {
            return Err(OperatorError::NonFiniteViewpoint);
        }
        let index = |k: usize| order.map_or(k as u32, |o| o[k]) as usize;
        let len = order.map_or(points.len(), <[u32]>::len);
        let bad_point = (0..len).map(index).filter(|&i| !points[i].is_finite()).min();
        if let Some(i) = bad_point {
            return Err(OperatorError::Hull(HullError::NonFinite { index: i }));
        }
        self.images.clear();
        self.images.reserve(len + 1);
        // The viewpoint itself, at the origin after translation, goes first.
        self.images.push(DVec3::ZERO);
        match order {
            Some(o) => self.images.extend(
                o.iter()
                    .map(|&i| invert_point(points[i as usize], center, inversion)),
            ),
            None => self
                .images
                .extend(points.iter().map(|&p| invert_point(p, center, inversion))),
        }
        // images[k + 1] is the image of point index(k).
        let bad_image = (0..len)
            .filter(|&k| !self.images[k + 1].is_finite())
            .map(index)
            .min();
        if let Some(i) = bad_image {
            return Err(OperatorError::ImageOutOfRange { index: i });
        }
        let hull = self.builder.build_presorted(&self.images, 0, false)?;
        // Vertices come ascending in image order; through an order they need sorting again.
        let mut out: Vec<u32> = hull
            .vertices
            .into_iter()
            .filter(|&k| k > 0)
            .map(|k| index(k as usize - 1) as u32)
            .filter(|&i| points[i as usize] != center)
            .collect();
        if order.is_some() {
            out.sort_unstable();
        }
        Ok(out)
    }

    /// The exponential-inversion hull of points given by their directions and log-distances
    /// from the centre ([`LogPolar`]): the positions (into `subset`, or into `rays` when `None`,
    /// in no particular order) of the points whose images `u·r^γ` are vertices of
    /// `conv(F(P) ∪ {C})`, the centre itself never among them. The same set as
    /// [`OperatorContext::hull_of_images_ordered`] on the points (the images are the same
    /// bits), without recomputing `ln r` for every γ. No parameter checks.
    ///
    /// ```
    /// use pitsil_core::{inversion::LogPolar, operators::OperatorContext, DVec3, Inversion};
    /// let pts: Vec<DVec3> = (0..200)
    ///     .map(|i| { let t = i as f64 * 0.7; DVec3::new(t.cos(), t.sin(), (i % 7) as f64 * 0.1) })
    ///     .collect();
    /// let c = DVec3::new(0.0, 0.0, 3.0);
    /// let rays: Vec<LogPolar> = pts.iter().map(|&p| LogPolar::of(p, c)).collect();
    /// let mut ctx = OperatorContext::new();
    /// let mut set = ctx.hull_of_log_polar(&rays, -0.01, None).unwrap();
    /// set.sort_unstable();
    /// assert_eq!(set, ctx.hull_of_images(&pts, c, Inversion::Exponential { gamma: -0.01 }).unwrap());
    /// ```
    pub fn hull_of_log_polar(
        &mut self,
        rays: &[LogPolar],
        gamma: f64,
        subset: Option<&[u32]>,
    ) -> Result<Vec<u32>, OperatorError> {
        match subset {
            Some(s) => self.hull_of_ray_images(s.len(), |k| rays[s[k] as usize], |r| r.image(gamma)),
            None => self.hull_of_ray_images(rays.len(), |k| rays[k], |r| r.image(gamma)),
        }
    }

    /// [`OperatorContext::hull_of_log_polar`] of every ray with γ varied over the directions by
    /// `field`: each image is `u·exp(γ·field.log_distance(ray))`, computed as the hull reads it,
    /// so the varied rays are never stored (the same set as the plain hull of the rays after
    /// [`GammaField::apply`]).
    ///
    /// ```
    /// use pitsil_core::{gamma::GammaField, inversion::LogPolar, noise::NoiseScale, operators::OperatorContext, DVec3};
    /// let pts: Vec<DVec3> = (0..4_000)
    ///     .map(|i| DVec3::new((i % 64) as f64, (i / 64) as f64, ((i % 13) as f64 * 0.7).sin()))
    ///     .collect();
    /// let eye = DVec3::new(32.0, 32.0, 100.0);
    /// let field = GammaField::of(&pts, eye, &NoiseScale { ratio: 0.2, coarse_ratio: 0.05 }).unwrap();
    /// let rays: Vec<LogPolar> = pts.iter().map(|&p| LogPolar::of(p, eye)).collect();
    /// let mut ctx = OperatorContext::new();
    /// let mut varied = ctx.hull_of_log_polar_varied(&rays, -0.01, &field).unwrap();
    /// let mut applied = rays.clone();
    /// field.apply(&mut applied);
    /// let mut plain = ctx.hull_of_log_polar(&applied, -0.01, None).unwrap();
    /// (varied.sort_unstable(), plain.sort_unstable());
    /// assert_eq!(varied, plain);
    /// ```
    pub fn hull_of_log_polar_varied(
        &mut self,
        rays: &[LogPolar],
        gamma: f64,
        field: &GammaField,
    ) -> Result<Vec<u32>, OperatorError> {
        self.hull_of_ray_images(
            rays.len(),
            |k| rays[k],
            |r| {
                LogPolar {
                    dir: r.dir,
                    ln_r: field.log_distance(r),
                }
                .image(gamma)
            },
        )
    }

    /// The hull of the centre and the images `image(ray(k))` for `k < len`: the positions `k`
    /// whose images are vertices, rays at the centre (zero direction) never among them.
    fn hull_of_ray_images(
        &mut self,
        len: usize,
        ray: impl Fn(usize) -> LogPolar,
        image: impl Fn(LogPolar) -> DVec3,
    ) -> Result<Vec<u32>, OperatorError> {
        // The viewpoint itself, at the origin, goes first; each block of images is scanned for
        // the hull while it is in cache.
        self.images.clear();
        self.images.reserve(len + 1);
        self.images.push(DVec3::ZERO);
        let mut scan = ScanBlocks::new();
        scan.add(&self.images);
        for start in (0..len).step_by(ScanBlocks::BLOCK) {
            let end = (start + ScanBlocks::BLOCK).min(len);
            let at = self.images.len();
            self.images.extend((start..end).map(|k| image(ray(k))));
            scan.add(&self.images[at..]);
        }
        // The hull's scan finds the first non-finite image (the centre, image 0, is finite).
        let hull = match self
            .builder
            .build_presorted_from_blocks(&self.images, scan, 0, false)
        {
            Err(HullError::NonFinite { index }) => {
                return Err(OperatorError::ImageOutOfRange { index: index - 1 })
            }
            built => built?,
        };
        Ok(hull
            .vertices
            .into_iter()
            .filter(|&k| k > 0 && ray(k as usize - 1).dir != DVec3::ZERO)
            .map(|k| k - 1)
            .collect())
    }
}

/// Hidden point removal: the indices of the points visible from `viewpoint`.
///
/// `inversion` is [`Inversion::Exponential`] with `γ < 0` (the paper) or
/// [`Inversion::SphericalFlip`] (Katz 2007).
///
/// ```
/// use pitsil_core::{hpr, DVec3, Inversion};
/// // Two points on one ray from the viewpoint: only the nearer one is visible.
/// let pts = vec![
///     DVec3::new(1.0, 0.0, 0.0), DVec3::new(2.0, 0.0, 0.0),
///     DVec3::new(1.5, 1.0, 0.0), DVec3::new(1.5, -1.0, 0.3), DVec3::new(1.5, 0.0, 1.0),
/// ];
/// let v = hpr(&pts, DVec3::ZERO, Inversion::Exponential { gamma: -0.1 }).unwrap();
/// assert!(v.contains(&0) && !v.contains(&1));
/// ```
pub fn hpr(points: &[DVec3], viewpoint: DVec3, inversion: Inversion) -> Result<Vec<u32>, OperatorError> {
    check_hpr(inversion)?;
    OperatorContext::new().hull_of_images(points, viewpoint, inversion)
}

/// Target point occlusion: the indices of the points that occlude `target` from observers at
/// infinity, with the exponential inversion `0 < γ < 1`.
///
/// ```
/// use pitsil_core::{tpo, DVec3};
/// // A target surrounded by a shell of 6 points: all of them occlude it.
/// let pts = vec![
///     DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z,
/// ];
/// assert_eq!(tpo(&pts, DVec3::ZERO, 0.5).unwrap(), vec![0, 1, 2, 3, 4, 5]);
/// ```
pub fn tpo(points: &[DVec3], target: DVec3, gamma: f64) -> Result<Vec<u32>, OperatorError> {
    check_tpo(gamma)?;
    OperatorContext::new().hull_of_images(points, target, Inversion::Exponential { gamma })
}
