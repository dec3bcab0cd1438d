//! The cascade's hulls one at a time: which hulls a view needs (the jobs), their exponents,
//! `V`, and one job's hull set, so that callers (the wasm worker pool) can run them apart and
//! [`super::combine`] their sets.

use super::{GammaChoice, ReduceOptions};
use crate::gamma::{auto_gamma_field, auto_gamma_with, GammaField};
use crate::hull::direction_order;
use crate::inversion::{log_polar_of_indices, Inversion, LogPolar};
use crate::noise::NoiseScale;
use crate::operators::{OperatorContext, OperatorError};
use glam::DVec3;

/// One hull of the cascade after `V` is known.
///
/// ```
/// use pitsil_core::{reduce::{cascade_jobs, job_gamma, CascadeJob}, ReduceOptions};
/// let o = ReduceOptions::paper();
/// assert_eq!(cascade_jobs(&o)[3], CascadeJob::Sil(0));
/// // With the paper's fixed γv, pit level 1 uses γv / e_1 (e_1 = 0.01) and silhouette
/// // level 1 −γv / s_1 (s_1 = 1).
/// assert!((job_gamma(-1e-5, &o, CascadeJob::Pit(0)) + 1e-3).abs() < 1e-15);
/// assert_eq!(job_gamma(-1e-5, &o, CascadeJob::Sil(0)), 1e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CascadeJob {
    /// Pit level j (0-based): `HPR_{γv/e_j}(P)`.
    Pit(usize),
    /// Silhouette level j (0-based): `TPO_{−γv/s_j}(V)` (of `P` in range mode).
    Sil(usize),
}

/// The jobs of a cascade, pits first: one per level.
///
/// ```
/// use pitsil_core::reduce::{cascade_jobs, CascadeJob};
/// let jobs = cascade_jobs(&pitsil_core::ReduceOptions::default());
/// assert_eq!(jobs[0], CascadeJob::Pit(0));
/// assert_eq!(jobs.len(), 6);
/// ```
pub fn cascade_jobs(options: &ReduceOptions) -> Vec<CascadeJob> {
    (0..options.pit_levels.len())
        .map(CascadeJob::Pit)
        .chain((0..options.sil_levels.len()).map(CascadeJob::Sil))
        .collect()
}

/// Pit exponent of the level with divisor `e = 0.01` when γv is automatic: pit level `e` uses
/// `γ = AUTO_PIT_GAMMA · 0.01 / e` (−3e−3, −1.5e−2, −3e−2 for the paper's divisors), or
/// [`PIT_GAMMA_MARGIN`]` · γv` if that is stronger.
///
/// Why not `γv / e`: γv is tuned to the sampling density (it must hide back points between front
/// samples, `crate::gamma`), but what a pit level removes — places whose radius of curvature,
/// seen from C, is below about `|γ|·r` — does not depend on the sampling. Tying pits to an
/// automatic γv made them grow with density; with fixed pit exponents the kept fraction stays in
/// the paper's range (8–30%) and changes little when the cloud is subsampled
/// (`benches/ACCURACY.md`). With a fixed γv (`--gamma-v G`, `--preset paper`) the paper's literal
/// `γv / e` is used.
///
/// ```
/// use pitsil_core::{reduce::{job_gamma, CascadeJob, AUTO_PIT_GAMMA}, ReduceOptions};
/// let o = ReduceOptions::default(); // automatic γv, e = 0.01, 0.002, 0.001
/// assert_eq!(job_gamma(-1e-5, &o, CascadeJob::Pit(0)), AUTO_PIT_GAMMA);
/// assert!((job_gamma(-1e-5, &o, CascadeJob::Pit(2)) - 10.0 * AUTO_PIT_GAMMA).abs() < 1e-15);
/// ```
pub const AUTO_PIT_GAMMA: f64 = -3e-3;

/// With the automatic γv, every pit exponent is at least this many times γv.
///
/// A pit level is `V \ HPR_γp`: the visible points that a stronger inversion drops. An exponent
/// at γv itself drops nothing, so where γv comes near [`AUTO_PIT_GAMMA`] (a sparse cloud, a near
/// view: γv is about −2.6e−3 on a 1/16 preview of a 30k-point bunny) the first level would be
/// nearly empty and the picture would lose its finest pits. At 1.5 times γv the level keeps a
/// band of concavities: from the bunny's elevated view 210,35 its 1/16 preview then keeps 0.77
/// of the fraction the full cloud keeps instead of 0.73, and the 12k-point armadillo's preview
/// from 90,0 keeps 1.23 of its full fraction (`tests/tests/progressive.rs`, both bounded by
/// 25%); at twice γv the armadillo's goes to 1.29. It binds only where γv is stronger than
/// `AUTO_PIT_GAMMA / 1.5` = −2e−3 (previews and sparse clouds; none of the benchmark meshes or
/// their quarter subsamples from the standard views).
///
/// ```
/// use pitsil_core::reduce::{job_gamma, CascadeJob, PIT_GAMMA_MARGIN};
/// let auto = pitsil_core::ReduceOptions::default();
/// // A sparse cloud's γv of −2.5e−3: the first level at 1.5·γv, not at γv's neighbour −3e−3.
/// let g = job_gamma(-2.5e-3, &auto, CascadeJob::Pit(0));
/// assert!((g - PIT_GAMMA_MARGIN * -2.5e-3).abs() < 1e-15);
/// ```
pub const PIT_GAMMA_MARGIN: f64 = 1.5;

/// The exponent of a job's inversion: for pits `γv/e_j` (fixed γv, the paper's Eq. 5) or
/// `AUTO_PIT_GAMMA·0.01/e_j` or `PIT_GAMMA_MARGIN·γv`, the stronger (automatic γv, see
/// [`AUTO_PIT_GAMMA`] and [`PIT_GAMMA_MARGIN`]); for silhouettes `−γv/s_j`.
///
/// ```
/// use pitsil_core::reduce::{job_gamma, CascadeJob};
/// let o = pitsil_core::ReduceOptions::paper();
/// assert_eq!(job_gamma(-1e-5, &o, CascadeJob::Pit(0)), -1e-3);
/// let auto = pitsil_core::ReduceOptions::default();
/// assert!((job_gamma(-1e-4, &auto, CascadeJob::Pit(1)) + 1.5e-2).abs() < 1e-12);
/// ```
pub fn job_gamma(gamma_v: f64, options: &ReduceOptions, job: CascadeJob) -> f64 {
    match job {
        CascadeJob::Pit(j) => match options.gamma_v {
            GammaChoice::Fixed(_) => gamma_v / options.pit_levels[j].e,
            GammaChoice::Auto => {
                (AUTO_PIT_GAMMA * 0.01 / options.pit_levels[j].e).min(PIT_GAMMA_MARGIN * gamma_v)
            }
        },
        CascadeJob::Sil(j) => -gamma_v / options.sil_levels[j].e,
    }
}

/// [`job_gamma`], with the check a silhouette level needs: its TPO exponent must lie in (0, 1)
/// (a large `|γv|` with a small divisor leaves it), else [`OperatorError::BadParameter`].
///
/// ```
/// use pitsil_core::reduce::{checked_job_gamma, CascadeJob};
/// let o = pitsil_core::ReduceOptions::paper();
/// assert_eq!(checked_job_gamma(-1e-5, &o, CascadeJob::Sil(0)), Ok(1e-5));
/// assert!(checked_job_gamma(-2.0, &o, CascadeJob::Sil(0)).is_err());
/// ```
pub fn checked_job_gamma(
    gamma_v: f64,
    options: &ReduceOptions,
    job: CascadeJob,
) -> Result<f64, OperatorError> {
    let g = job_gamma(gamma_v, options, job);
    match job {
        CascadeJob::Sil(j) if !(g > 0.0 && g < 1.0) => Err(OperatorError::BadParameter(format!(
            "silhouette level {} gives TPO gamma {g}, outside (0, 1)",
            j + 1
        ))),
        _ => Ok(g),
    }
}

/// The γv that `options` asks for on these points.
///
/// ```
/// let g = pitsil_core::reduce::resolve_gamma(&[], pitsil_core::DVec3::ZERO, &pitsil_core::ReduceOptions::paper());
/// assert_eq!(g, -1e-5);
/// ```
pub fn resolve_gamma(points: &[DVec3], viewpoint: DVec3, options: &ReduceOptions) -> f64 {
    resolve_gamma_with(points, viewpoint, options, || NoiseScale::of(points))
}

/// [`resolve_gamma`] with the cloud's [`NoiseScale`] from `noise`, called only for the
/// automatic γv (so that a caller holding one cloud measures it once).
///
/// ```
/// use pitsil_core::{noise::NoiseScale, reduce::resolve_gamma_with, DVec3, ReduceOptions};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let paper = ReduceOptions::paper();
/// assert_eq!(resolve_gamma_with(&pts, DVec3::splat(3.0), &paper, || unreachable!()), -1e-5);
/// ```
pub fn resolve_gamma_with(
    points: &[DVec3],
    viewpoint: DVec3,
    options: &ReduceOptions,
    noise: impl FnOnce() -> NoiseScale,
) -> f64 {
    match options.gamma_v {
        GammaChoice::Fixed(g) => g,
        GammaChoice::Auto => auto_gamma_with(points, viewpoint, &noise()),
    }
}

/// The [`GammaField`] that [`reduce()`](crate::reduce()) varies the automatic γv by in the hull
/// of `V`: `None` for a fixed γv, in range mode (`V` is every point) and on a clean cloud.
/// `noise` is called only when a field may be needed.
///
/// ```
/// use pitsil_core::{noise::NoiseScale, reduce::visible_field, DVec3, GammaChoice, ReduceOptions};
/// let pts: Vec<DVec3> = (0..4_000).map(|i| DVec3::new((i % 64) as f64, (i / 64) as f64, 0.0)).collect();
/// let (eye, noisy) = (DVec3::new(32.0, 32.0, 100.0), NoiseScale { ratio: 0.2, coarse_ratio: 0.05 });
/// let auto = ReduceOptions::default();
/// assert!(visible_field(&pts, eye, &auto, || noisy).is_some());
/// assert_eq!(visible_field(&pts, eye, &auto, NoiseScale::default), None);
/// let fixed = auto.with_gamma_v(GammaChoice::Fixed(-1e-4));
/// assert_eq!(visible_field(&pts, eye, &fixed, || unreachable!()), None);
/// ```
pub fn visible_field(
    points: &[DVec3],
    viewpoint: DVec3,
    options: &ReduceOptions,
    noise: impl FnOnce() -> NoiseScale,
) -> Option<GammaField> {
    match options.gamma_v {
        GammaChoice::Auto if !options.range => GammaField::of(points, viewpoint, &noise()),
        _ => None,
    }
}

/// [`resolve_gamma_with`] and [`visible_field`] together, from one pass over the points for the
/// automatic γv ([`auto_gamma_field`]).
///
/// ```
/// use pitsil_core::{noise::NoiseScale, reduce::*, DVec3, ReduceOptions};
/// let pts: Vec<DVec3> = (0..4_000).map(|i| DVec3::new((i % 64) as f64, (i / 64) as f64, 0.0)).collect();
/// let (eye, noisy) = (DVec3::new(32.0, 32.0, 100.0), NoiseScale { ratio: 0.2, coarse_ratio: 0.05 });
/// let o = ReduceOptions::default();
/// let (g, field) = resolve_view_gamma_with(&pts, eye, &o, || noisy);
/// assert_eq!(g, resolve_gamma_with(&pts, eye, &o, || noisy));
/// assert_eq!(field, visible_field(&pts, eye, &o, || noisy));
/// ```
pub fn resolve_view_gamma_with(
    points: &[DVec3],
    viewpoint: DVec3,
    options: &ReduceOptions,
    noise: impl FnOnce() -> NoiseScale,
) -> (f64, Option<GammaField>) {
    match options.gamma_v {
        GammaChoice::Fixed(g) => (g, None),
        GammaChoice::Auto if options.range => (auto_gamma_with(points, viewpoint, &noise()), None),
        GammaChoice::Auto => auto_gamma_field(points, viewpoint, &noise()),
    }
}

/// `V` as a mask: `HPR_γv(P)` (with the automatic γv, varied by its [`visible_field`]), or every
/// point in range mode.
///
/// ```
/// use pitsil_core::{reduce::visible_mask, operators::OperatorContext, DVec3, ReduceOptions};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let v = visible_mask(&mut OperatorContext::new(), &pts, DVec3::splat(3.0), -0.1, &ReduceOptions::default()).unwrap();
/// assert_eq!(v.len(), 4);
/// ```
pub fn visible_mask(
    ctx: &mut OperatorContext,
    points: &[DVec3],
    viewpoint: DVec3,
    gamma_v: f64,
    options: &ReduceOptions,
) -> Result<Vec<bool>, OperatorError> {
    visible_mask_with(ctx, points, viewpoint, gamma_v, options, || {
        NoiseScale::of(points)
    })
}

/// [`visible_mask`] with the cloud's [`NoiseScale`] from `noise` (called only for the automatic
/// γv).
///
/// ```
/// use pitsil_core::{noise::NoiseScale, reduce::visible_mask_with, operators::OperatorContext, DVec3, ReduceOptions};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let o = ReduceOptions::default();
/// let v = visible_mask_with(&mut OperatorContext::new(), &pts, DVec3::splat(3.0), -0.1, &o, NoiseScale::default).unwrap();
/// assert_eq!(v, vec![true; 4]);
/// ```
pub fn visible_mask_with(
    ctx: &mut OperatorContext,
    points: &[DVec3],
    viewpoint: DVec3,
    gamma_v: f64,
    options: &ReduceOptions,
    noise: impl FnOnce() -> NoiseScale,
) -> Result<Vec<bool>, OperatorError> {
    if options.range {
        return Ok(vec![true; points.len()]);
    }
    let order = direction_order(points, viewpoint);
    // Non-finite points are named by the plain hull's check.
    let field = match points.iter().all(|p| p.is_finite()) {
        true => visible_field(points, viewpoint, options, noise),
        false => None,
    };
    let v = match field {
        None => {
            let inversion = Inversion::Exponential { gamma: gamma_v };
            ctx.hull_of_images_ordered(points, viewpoint, inversion, Some(&order))?
        }
        Some(field) => {
            let mut rays = vec![LogPolar::default(); order.len()];
            log_polar_of_indices(points, &order, viewpoint, &mut rays);
            let at = |k: usize| order[k];
            ctx.hull_of_log_polar_varied(&rays, gamma_v, &field)
                .map_err(|e| match e {
                    OperatorError::ImageOutOfRange { index } => OperatorError::ImageOutOfRange {
                        index: at(index) as usize,
                    },
                    e => e,
                })?
                .into_iter()
                .map(|k| at(k as usize))
                .collect()
        }
    };
    let mut mask = vec![false; points.len()];
    for i in v {
        mask[i as usize] = true;
    }
    Ok(mask)
}

/// Hidden point removal with the automatic γv, as [`reduce()`](crate::reduce()) takes `V`: γv
/// and the visible indices (ascending), the hull varied by the [`GammaField`] on a noisy cloud.
/// The errors are [`crate::hpr`]'s.
///
/// ```
/// use pitsil_core::{gamma::auto_gamma, hpr, reduce::auto_visible, DVec3, Inversion};
/// let pts: Vec<DVec3> = (0..2000)
///     .map(|i| { let t = i as f64 * 2.4; let z = 1.0 - i as f64 / 1000.0; let r = (1.0 - z * z).sqrt();
///                DVec3::new(r * t.cos(), r * t.sin(), z) })
///     .collect();
/// let c = DVec3::new(0.0, 0.0, 4.0);
/// let (g, v) = auto_visible(&pts, c).unwrap();
/// assert_eq!(g, auto_gamma(&pts, c));
/// // A clean cloud: plain HPR with that γv.
/// assert_eq!(v, hpr(&pts, c, Inversion::Exponential { gamma: g }).unwrap());
/// ```
pub fn auto_visible(points: &[DVec3], viewpoint: DVec3) -> Result<(f64, Vec<u32>), OperatorError> {
    auto_visible_with(points, viewpoint, &NoiseScale::of(points))
}

/// [`auto_visible`] with the cloud's [`NoiseScale`] already measured.
///
/// ```
/// use pitsil_core::{noise::NoiseScale, reduce::{auto_visible, auto_visible_with}, DVec3};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let c = DVec3::splat(3.0);
/// assert_eq!(auto_visible_with(&pts, c, &NoiseScale::of(&pts)), auto_visible(&pts, c));
/// ```
pub fn auto_visible_with(
    points: &[DVec3],
    viewpoint: DVec3,
    noise: &NoiseScale,
) -> Result<(f64, Vec<u32>), OperatorError> {
    let options = ReduceOptions::default();
    let gamma = auto_gamma_with(points, viewpoint, noise);
    let mask = visible_mask_with(
        &mut OperatorContext::new(),
        points,
        viewpoint,
        gamma,
        &options,
        || *noise,
    )?;
    Ok((
        gamma,
        (0..mask.len() as u32).filter(|&i| mask[i as usize]).collect(),
    ))
}

/// Runs one job: the indices (into `points`, ascending) of its operator's hull set.
/// `visible` is `V` from [`visible_mask`]; silhouette jobs take their hull of `V` only. Pit jobs
/// use the exponents [`reduce()`](crate::reduce()) uses (with the automatic γv, capped for a noisy cloud by
/// [`crate::gamma::noise_aware_options`]), so [`combine`](super::combine) of every job's set equals `reduce`.
///
/// ```
/// use pitsil_core::{reduce::*, operators::OperatorContext, DVec3, ReduceOptions};
/// let pts: Vec<DVec3> = (0..300)
///     .map(|i| { let t = i as f64 * 2.4; let z = 1.0 - i as f64 / 150.0; let r = (1.0 - z * z).sqrt();
///                DVec3::new(r * t.cos(), r * t.sin(), z) * (1.0 + 0.1 * (5.0 * t).sin()) })
///     .collect();
/// let o = ReduceOptions::default();
/// let mut ctx = OperatorContext::new();
/// let (c, g) = (DVec3::splat(3.0), -1e-3);
/// let set = run_job(&mut ctx, &pts, c, g, &[true; 4], &o, CascadeJob::Pit(0)).unwrap();
/// // Pit level 1's hull is HPR with its own γ.
/// let gamma = job_gamma(g, &o, CascadeJob::Pit(0));
/// assert_eq!(set, pitsil_core::hpr(&pts, c, pitsil_core::Inversion::Exponential { gamma }).unwrap());
/// assert!(!set.is_empty() && set.len() < pts.len());
/// ```
pub fn run_job(
    ctx: &mut OperatorContext,
    points: &[DVec3],
    viewpoint: DVec3,
    gamma_v: f64,
    visible: &[bool],
    options: &ReduceOptions,
    job: CascadeJob,
) -> Result<Vec<u32>, OperatorError> {
    // The pit exponents as `reduce` uses them: capped for a noisy cloud with the automatic γv.
    let options = &crate::gamma::noise_aware_options(points, options, gamma_v);
    let g = checked_job_gamma(gamma_v, options, job)?;
    let inversion = Inversion::Exponential { gamma: g };
    let mut order = direction_order(points, viewpoint);
    match job {
        CascadeJob::Pit(_) => ctx.hull_of_images_ordered(points, viewpoint, inversion, Some(&order)),
        CascadeJob::Sil(_) => {
            // The silhouette hulls read V only (every point in range mode).
            order.retain(|&i| visible.get(i as usize) == Some(&true));
            ctx.hull_of_images_ordered(points, viewpoint, inversion, Some(&order))
        }
    }
}
