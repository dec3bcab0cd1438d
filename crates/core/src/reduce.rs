//! The Katz & Tal reduction: pits, silhouettes and the tone cascade (paper §4–5).
//!
//! Generic clouds (paper Eq. 4–6):
//! `V = HPR_γv(P)`, pit level j `V \ HPR_{γp_j}(P)`, silhouette level j `V \ TPO_{−γv/s_j}(V)`,
//! with `γp_j = γv/e_j` for a fixed γv (the paper) and `γp_j = −3e−3·0.01/e_j` for the
//! automatic γv ([`AUTO_PIT_GAMMA`] says why).
//! Range data (one scan from one sensor, paper §5): `V = P`, pits `P \ HPR_{γv/e_j}(P)`,
//! silhouettes `P \ TPO_{−γv/s_j}(P)`.
//!
//! Selection: point `i` has the seeded draw `t_i` ([`crate::rng::uniform`]); it is kept when for
//! some level j it is in pit level j with `t_i ≤ pit_tone_j`, or in silhouette level j with
//! `t_i ≤ sil_tone_j`. Levels need not be nested: every level is tested.

mod cascade;
mod combine;
mod distinct;
mod error;
mod jobs;
mod options;
mod reducer;

pub use combine::{combine, Reduction};
pub(crate) use combine::{combine_with, SetMembers};
pub use error::ReduceError;
pub use jobs::{
    auto_visible, auto_visible_with, cascade_jobs, checked_job_gamma, job_gamma, resolve_gamma,
    resolve_gamma_with, resolve_view_gamma_with, run_job, visible_field, visible_mask, visible_mask_with,
    CascadeJob, AUTO_PIT_GAMMA, PIT_GAMMA_MARGIN,
};
pub use options::{GammaChoice, Level, ReduceOptions, DEFAULT_SIL_LEVELS, PAPER_GAMMA_V, PAPER_PIT_LEVELS};
pub use reducer::CloudReducer;

use crate::cancel::CancelToken;
use crate::operators::OperatorError;
use crate::HullError;
use glam::DVec3;
use std::fmt;

/// Runs the reduction of `points` seen from `viewpoint`.
///
/// All points must be finite (readers drop invalid pixels before calling this).
///
/// ```
/// use pitsil_core::{reduce, DVec3, ReduceOptions};
/// // A small bumpy sphere seen from outside.
/// let pts: Vec<DVec3> = (0..2000)
///     .map(|i| {
///         let t = i as f64 * 2.399963;
///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
///         DVec3::new(r * t.cos(), r * t.sin(), z)
///     })
///     .collect();
/// let out = reduce(&pts, DVec3::new(0.0, 0.0, 5.0), &ReduceOptions::default()).unwrap();
/// assert_eq!(out.selected.len(), pts.len());
/// assert!(out.selected_indices.len() < out.visible_count());
/// ```
pub fn reduce(points: &[DVec3], viewpoint: DVec3, options: &ReduceOptions) -> Result<Reduction, ReduceError> {
    reduce_with_progress(points, viewpoint, options, &|| {})
}

/// [`reduce`], calling `on_hull` after each hull (V, then every cascade level; from the worker
/// thread that finished it), e.g. to advance a progress bar. Same result as [`reduce`].
///
/// ```
/// use pitsil_core::{reduce::reduce_with_progress, DVec3, ReduceOptions};
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// let pts: Vec<DVec3> = (0..500).map(|i| {
///     let t = i as f64 * 2.399963;
///     let z = 1.0 - 2.0 * (i as f64 + 0.5) / 500.0;
///     let r = (1.0 - z * z).sqrt();
///     DVec3::new(r * t.cos(), r * t.sin(), z)
/// }).collect();
/// let hulls = AtomicUsize::new(0);
/// let o = ReduceOptions::default();
/// let r = reduce_with_progress(&pts, DVec3::new(0.0, 0.0, 5.0), &o, &|| { hulls.fetch_add(1, Ordering::Relaxed); }).unwrap();
/// assert_eq!(hulls.load(Ordering::Relaxed), 7);
/// assert_eq!(r, pitsil_core::reduce(&pts, DVec3::new(0.0, 0.0, 5.0), &o).unwrap());
/// ```
pub fn reduce_with_progress(
    points: &[DVec3],
    viewpoint: DVec3,
    options: &ReduceOptions,
    on_hull: &(dyn Fn() + Sync),
) -> Result<Reduction, ReduceError> {
    reduce_with(
        points,
        viewpoint,
        options,
        &Control {
            on_hull,
            cancel: None,
        },
    )
}

/// What a caller of [`reduce_with`] can do while it runs: follow its progress and cancel it.
///
/// ```
/// use pitsil_core::{cancel::CancelToken, reduce::Control};
/// let token = CancelToken::new();
/// let control = Control { cancel: Some(&token), ..Control::default() };
/// assert!(control.cancel.is_some());
/// ```
#[derive(Clone, Copy)]
pub struct Control<'a> {
    /// Called after each hull (V, then every cascade level; from the worker thread that
    /// finished it), e.g. to advance a progress bar.
    pub on_hull: &'a (dyn Fn() + Sync),
    /// When this token is cancelled the reduction stops (before its next hull, and inside a
    /// hull within a few thousand insertions) and returns [`ReduceError::Cancelled`].
    pub cancel: Option<&'a CancelToken>,
}

impl Default for Control<'_> {
    fn default() -> Self {
        Control {
            on_hull: &|| {},
            cancel: None,
        }
    }
}

impl fmt::Debug for Control<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Control")
            .field("cancel", &self.cancel)
            .finish_non_exhaustive()
    }
}

/// [`reduce`] under a [`Control`]: progress after each hull, and cancellation, checked before
/// each hull and every few thousand insertions inside one, which ends the work with
/// [`ReduceError::Cancelled`]. Unless cancelled, the same
/// result as [`reduce`].
///
/// ```
/// use pitsil_core::{cancel::CancelToken, reduce::{reduce_with, Control}, DVec3, ReduceError, ReduceOptions};
/// let pts: Vec<DVec3> = (0..500).map(|i| {
///     let t = i as f64 * 2.399963;
///     let z = 1.0 - 2.0 * (i as f64 + 0.5) / 500.0;
///     let r = (1.0 - z * z).sqrt();
///     DVec3::new(r * t.cos(), r * t.sin(), z)
/// }).collect();
/// let (c, o) = (DVec3::new(0.0, 0.0, 5.0), ReduceOptions::default());
/// let token = CancelToken::new();
/// let control = Control { cancel: Some(&token), ..Control::default() };
/// assert_eq!(reduce_with(&pts, c, &o, &control).unwrap(), pitsil_core::reduce(&pts, c, &o).unwrap());
/// token.cancel(); // the camera moved on
/// assert_eq!(reduce_with(&pts, c, &o, &control), Err(ReduceError::Cancelled));
/// ```
pub fn reduce_with(
    points: &[DVec3],
    viewpoint: DVec3,
    options: &ReduceOptions,
    control: &Control,
) -> Result<Reduction, ReduceError> {
    CloudReducer::new(points).reduce_with(viewpoint, options, control)
}

/// The first point with a NaN or infinite coordinate, as the error the hulls give for it.
fn check_finite(points: &[DVec3]) -> Result<(), ReduceError> {
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(OperatorError::Hull(HullError::NonFinite { index }).into()),
        None => Ok(()),
    }
}
