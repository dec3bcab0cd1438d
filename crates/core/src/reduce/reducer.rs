//! Reductions of one cloud from successive viewpoints (a camera orbiting it).

use super::cascade::{self, ViewRays, Workspaces};
use super::distinct::Distinct;
use super::{check_finite, resolve_gamma_with, Control, ReduceError, ReduceOptions, Reduction};
use crate::hull::direction_order_with;
use crate::noise::NoiseScale;
use crate::operators::OperatorError;
use crate::parallel::join;
use glam::DVec3;

/// A cloud held for reductions from successive viewpoints, each result identical to
/// [`crate::reduce()`]'s from that viewpoint.
///
/// What does not depend on the view is done once: the finiteness check, the merging of exact
/// duplicates (at the first reduction, beside its direction order) and the measurement of the
/// cloud's noise (beside it too, with γv). What does is done in memory kept from the previous
/// view: the direction order and log-distances of the points, and
/// every worker's hull workspace (images, faces, insertion order), whose pages then stay mapped. The reducer holds about as much memory
/// between views as one reduction needs at its peak; drop it to free that.
///
/// ```
/// use pitsil_core::{reduce::CloudReducer, DVec3, ReduceOptions};
/// let pts: Vec<DVec3> = (0..3000)
///     .map(|i| {
///         let t = i as f64 * 2.399963;
///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 3000.0;
///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
///         DVec3::new(r * t.cos(), r * t.sin(), z)
///     })
///     .collect();
/// let o = ReduceOptions::default();
/// let mut reducer = CloudReducer::new(&pts);
/// for k in 0..3 {
///     let a = k as f64 * 2f64.to_radians();
///     let eye = DVec3::new(5.0 * a.sin(), 0.0, 5.0 * a.cos());
///     assert_eq!(reducer.reduce(eye, &o).unwrap(), pitsil_core::reduce(&pts, eye, &o).unwrap());
/// }
/// ```
pub struct CloudReducer<'a> {
    points: &'a [DVec3],
    finite: Result<(), ReduceError>,
    /// The exact duplicates, merged at the first reduction.
    distinct: Option<Distinct>,
    rays: ViewRays,
    workspaces: Workspaces,
    /// The cloud's noise at two scales, measured at the first reduction that needs it (the
    /// automatic γv and pit levels read it).
    noise: Option<NoiseScale>,
}

impl<'a> CloudReducer<'a> {
    /// A reducer for `points` (all finite, else every reduction returns the error for the
    /// first bad point).
    ///
    /// ```
    /// use pitsil_core::{reduce::CloudReducer, DVec3, ReduceError, ReduceOptions};
    /// let bad = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(f64::NAN)];
    /// let e = CloudReducer::new(&bad).reduce(DVec3::splat(3.0), &ReduceOptions::default());
    /// assert!(matches!(e, Err(ReduceError::Operator(_))));
    /// ```
    pub fn new(points: &'a [DVec3]) -> Self {
        CloudReducer {
            points,
            noise: None,
            distinct: None,
            finite: check_finite(points),
            rays: ViewRays::default(),
            workspaces: Workspaces::default(),
        }
    }

    /// The points of the reducer.
    ///
    /// ```
    /// let pts = [pitsil_core::DVec3::X];
    /// assert_eq!(pitsil_core::reduce::CloudReducer::new(&pts).points().len(), 1);
    /// ```
    pub fn points(&self) -> &'a [DVec3] {
        self.points
    }

    /// [`crate::reduce()`] of the reducer's points from `viewpoint`.
    ///
    /// ```
    /// use pitsil_core::{reduce::CloudReducer, DVec3, ReduceOptions};
    /// let pts: Vec<DVec3> = (0..2000)
    ///     .map(|i| {
    ///         let t = i as f64 * 2.399963;
    ///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
    ///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
    ///         DVec3::new(r * t.cos(), r * t.sin(), z)
    ///     })
    ///     .collect();
    /// let o = ReduceOptions::default();
    /// let mut reducer = CloudReducer::new(&pts);
    /// for z in [5.0, 4.0] {
    ///     let c = DVec3::new(0.0, 1.0, z);
    ///     assert_eq!(reducer.reduce(c, &o).unwrap(), pitsil_core::reduce(&pts, c, &o).unwrap());
    /// }
    /// ```
    pub fn reduce(&mut self, viewpoint: DVec3, options: &ReduceOptions) -> Result<Reduction, ReduceError> {
        self.reduce_with(viewpoint, options, &Control::default())
    }

    /// [`super::reduce_with`] of the reducer's points from `viewpoint`.
    ///
    /// ```
    /// use pitsil_core::{cancel::CancelToken, reduce::{CloudReducer, Control}, DVec3, ReduceError, ReduceOptions};
    /// let pts: Vec<DVec3> = (0..2000)
    ///     .map(|i| {
    ///         let t = i as f64 * 2.399963;
    ///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
    ///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
    ///         DVec3::new(r * t.cos(), r * t.sin(), z)
    ///     })
    ///     .collect();
    /// let token = CancelToken::new();
    /// token.cancel();
    /// let control = Control { cancel: Some(&token), ..Control::default() };
    /// let mut reducer = CloudReducer::new(&pts);
    /// let r = reducer.reduce_with(DVec3::new(0.0, 0.0, 5.0), &ReduceOptions::default(), &control);
    /// assert_eq!(r, Err(ReduceError::Cancelled));
    /// ```
    pub fn reduce_with(
        &mut self,
        viewpoint: DVec3,
        options: &ReduceOptions,
        control: &Control,
    ) -> Result<Reduction, ReduceError> {
        options.validate()?;
        if !viewpoint.is_finite() {
            return Err(OperatorError::NonFiniteViewpoint.into());
        }
        self.finite.clone()?;
        if control.cancel.is_some_and(|c| c.is_cancelled()) {
            return Err(ReduceError::Cancelled);
        }
        let (points, parallel) = (self.points, options.parallel);
        // γv, the direction order and (at the first view) the merging of duplicates do not
        // depend on one another: they run side by side.
        let scratch = match self.distinct {
            None => Some(self.rays.table_scratch(points.len())),
            Some(_) => None,
        };
        let cached = &mut self.noise;
        let (gamma_v, (merged, order)) = join(
            parallel,
            || {
                resolve_gamma_with(points, viewpoint, options, || {
                    *cached.get_or_insert_with(|| NoiseScale::of(points))
                })
            },
            || {
                join(
                    parallel,
                    || scratch.map(|s| Distinct::of(points, s)),
                    || direction_order_with(points, viewpoint, parallel),
                )
            },
        );
        let distinct = self.distinct.get_or_insert_with(|| merged.unwrap_or_default());
        let cached = &mut self.noise;
        let noise = || *cached.get_or_insert_with(|| NoiseScale::of(points));
        let options = &crate::gamma::noise_aware_options_with(noise, options, gamma_v);
        self.rays.fill(points, distinct, viewpoint, order, parallel);
        cascade::run(
            points.len(),
            &self.rays,
            gamma_v,
            options,
            &self.workspaces,
            control,
        )
    }
}
