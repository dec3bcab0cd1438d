//! Reductions of one cloud from successive viewpoints (a camera orbiting it).

use super::cascade::{self, ViewRays, Workspaces};
use super::distinct::Distinct;
use super::{check_finite, resolve_view_gamma_with, Control, ReduceError, ReduceOptions, Reduction};
use crate::hull::direction_order_with;
use crate::noise::NoiseScale;
use crate::operators::OperatorError;
use crate::parallel::join;
use crate::progressive::{
    preview_indices, preview_of, subsample_points, with_subsample_of, Preview, SubsampleOf,
};
use glam::DVec3;
use std::borrow::Cow;

/// A cloud held for reductions from successive viewpoints, each result identical to
/// [`crate::reduce()`]'s from that viewpoint.
///
/// What does not depend on the view is done once: the finiteness check, the merging of exact
/// duplicates (at the first reduction, beside its direction order) and the measurement of the
/// cloud's noise (beside it too, with γv). What does is done in memory kept from the previous
/// view: the direction order and log-distances of the points, and
/// every worker's hull workspace (images, faces, insertion order), whose pages then stay mapped.
/// [`CloudReducer::preview`] keeps a reducer of the preview's subsample the same way. The
/// reducer holds about as much memory between views as one reduction needs at its peak (a
/// preview adds its subsample's share); drop it to free that.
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
    /// The cloud: borrowed ([`CloudReducer::new`]) or owned ([`CloudReducer::from_vec`]).
    points: Cow<'a, [DVec3]>,
    finite: Result<(), ReduceError>,
    /// The exact duplicates, merged at the first reduction.
    distinct: Option<Distinct>,
    rays: ViewRays,
    workspaces: Workspaces,
    /// The cloud's noise at two scales, measured at the first reduction that needs it (the
    /// automatic γv and pit levels read it).
    noise: Option<NoiseScale>,
    /// The subsample of the last preview and a reducer of its points.
    preview: Option<Box<PreviewReducer>>,
}

/// The subsample of a preview factor and seed, held with a reducer of its points.
struct PreviewReducer {
    factor: usize,
    seed: u64,
    subsample: Vec<u32>,
    reducer: CloudReducer<'static>,
}

impl CloudReducer<'static> {
    /// A reducer that owns `points` (for a caller that cannot keep a borrow alive between
    /// views, such as a binding to another language); otherwise the same as
    /// [`CloudReducer::new`].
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
    /// let (eye, o) = (DVec3::new(0.0, 1.0, 5.0), ReduceOptions::default());
    /// let expected = pitsil_core::reduce(&pts, eye, &o).unwrap();
    /// let mut reducer = CloudReducer::from_vec(pts);
    /// assert_eq!(reducer.reduce(eye, &o).unwrap(), expected);
    /// ```
    pub fn from_vec(points: Vec<DVec3>) -> Self {
        Self::of(Cow::Owned(points))
    }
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
        Self::of(Cow::Borrowed(points))
    }

    fn of(points: Cow<'a, [DVec3]>) -> Self {
        CloudReducer {
            finite: check_finite(&points),
            points,
            noise: None,
            distinct: None,
            preview: None,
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
    pub fn points(&self) -> &[DVec3] {
        &self.points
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
        let (points, parallel) = (&*self.points, options.parallel);
        // γv, the direction order and (at the first view) the merging of duplicates do not
        // depend on one another: they run side by side.
        let scratch = match self.distinct {
            None => Some(self.rays.table_scratch(points.len())),
            Some(_) => None,
        };
        let cached = &mut self.noise;
        let ((gamma_v, field), (merged, order)) = join(
            parallel,
            || {
                resolve_view_gamma_with(points, viewpoint, options, || {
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
            field.as_ref(),
            options,
            &self.workspaces,
            control,
        )
    }

    /// [`reduce_preview`](crate::progressive::reduce_preview) of the reducer's points from
    /// `viewpoint`: the same [`Preview`], from a reducer of the subsample kept between calls
    /// with the same `factor` and `options.seed` (which draws the subsample).
    ///
    /// ```
    /// use pitsil_core::{progressive::reduce_preview, reduce::CloudReducer, DVec3, ReduceOptions};
    /// let pts: Vec<DVec3> = (0..16_000)
    ///     .map(|i| {
    ///         let t = i as f64 * 2.399963;
    ///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 16_000.0;
    ///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
    ///         DVec3::new(r * t.cos(), r * t.sin(), z)
    ///     })
    ///     .collect();
    /// let o = ReduceOptions::default();
    /// let mut reducer = CloudReducer::new(&pts);
    /// for x in [0.0, 0.5] {
    ///     let eye = DVec3::new(x, 0.0, 5.0);
    ///     let preview = reducer.preview(eye, &o, 16).unwrap();
    ///     assert_eq!(preview.subsample.len(), 1000);
    ///     assert_eq!(preview, reduce_preview(&pts, eye, &o, 16).unwrap());
    /// }
    /// ```
    pub fn preview(
        &mut self,
        viewpoint: DVec3,
        options: &ReduceOptions,
        factor: usize,
    ) -> Result<Preview, ReduceError> {
        self.preview_with(viewpoint, options, factor, &Control::default())
    }

    /// [`CloudReducer::preview`] under a [`Control`] (progress after each hull, cancellation),
    /// as [`reduce_preview_with`](crate::progressive::reduce_preview_with).
    ///
    /// ```
    /// use pitsil_core::{cancel::CancelToken, reduce::{CloudReducer, Control}, DVec3, ReduceError, ReduceOptions};
    /// let pts: Vec<DVec3> = (0..800).map(|i| DVec3::new((i as f64).sin(), (i as f64 * 0.3).cos(), (i % 9) as f64)).collect();
    /// let token = CancelToken::new();
    /// token.cancel();
    /// let control = Control { cancel: Some(&token), ..Control::default() };
    /// let r = CloudReducer::new(&pts).preview_with(DVec3::splat(30.0), &ReduceOptions::default(), 4, &control);
    /// assert_eq!(r, Err(ReduceError::Cancelled));
    /// ```
    pub fn preview_with(
        &mut self,
        viewpoint: DVec3,
        options: &ReduceOptions,
        factor: usize,
        control: &Control,
    ) -> Result<Preview, ReduceError> {
        // Factors 0 and 1 both preview the whole cloud.
        let factor = factor.max(1);
        let mut preview = match self.preview.take() {
            Some(p) if p.factor == factor && p.seed == options.seed => p,
            _ => {
                let subsample = preview_indices(self.points.len(), factor, options.seed);
                let points = subsample_points(&self.points, &subsample);
                Box::new(PreviewReducer {
                    factor,
                    seed: options.seed,
                    subsample,
                    reducer: CloudReducer::from_vec(points),
                })
            }
        };
        let points = &self.points;
        let cached = &mut self.noise;
        let m = preview.subsample.len();
        let options = &with_subsample_of(options, || {
            SubsampleOf::measured(
                *cached.get_or_insert_with(|| NoiseScale::of(points)),
                points.len(),
                m,
            )
        });
        let reduction = preview.reducer.reduce_with(viewpoint, options, control);
        let result = preview_of(preview.subsample.clone(), reduction);
        self.preview = Some(preview);
        result
    }
}
