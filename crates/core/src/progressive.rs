//! Progressive reduction: a quick preview of a view from a fixed, seeded subsample of the
//! cloud, before the full result.
//!
//! The subsample is a prefix of a seeded permutation of the point indices, so it is the same
//! for every viewpoint, thread count and platform: while a user orbits, previews of consecutive
//! views are drawn from the same points and do not flicker. [`reduce_preview`] reduces the
//! subsample as a cloud of its own (an automatic γv is chosen for the subsample's density, and
//! its pit levels read the full cloud's noise: [`SubsampleOf`]), and maps its selection to the
//! full cloud's indices; the full result is [`crate::reduce()`]'s.
//! For the views of an orbit, [`CloudReducer::preview`](crate::reduce::CloudReducer::preview)
//! gives the same previews from a reducer of the subsample that it keeps between views.
//!
//! ```
//! use pitsil_core::progressive::preview_indices;
//! let subset = preview_indices(1000, 16, 0);
//! assert_eq!(subset.len(), 63); // ⌈1000 / 16⌉
//! assert!(subset.windows(2).all(|w| w[0] < w[1]));
//! assert_eq!(subset, preview_indices(1000, 16, 0));
//! ```

use crate::noise::NoiseScale;
use crate::operators::OperatorError;
use crate::reduce::{reduce_with, Control, ReduceError, ReduceOptions, Reduction};
use crate::rng::uniform;
use crate::HullError;
use glam::DVec3;

/// The indices of the preview subsample of a cloud of `n` points: the first `⌈n / factor⌉`
/// entries of the permutation of `0..n` that orders the points by their draws
/// [`uniform`]`(seed, i)` (ties by index), returned in ascending order.
///
/// A `factor` of 0 or 1 gives every index. The subsample for a larger `n` is not related to the
/// one for a smaller `n`; for one cloud it never changes.
///
/// ```
/// use pitsil_core::progressive::preview_indices;
/// assert_eq!(preview_indices(5, 1, 9), vec![0, 1, 2, 3, 4]);
/// let a = preview_indices(10_000, 16, 1);
/// let b = preview_indices(10_000, 16, 2);
/// assert_eq!(a.len(), 625);
/// assert_ne!(a, b);
/// // A smaller factor's subsample holds the larger one's: both are prefixes of one permutation.
/// let quarter = preview_indices(10_000, 4, 1);
/// assert!(a.iter().all(|i| quarter.binary_search(i).is_ok()));
/// ```
pub fn preview_indices(n: usize, factor: usize, seed: u64) -> Vec<u32> {
    if factor <= 1 {
        return (0..n as u32).collect();
    }
    let m = n.div_ceil(factor);
    let mut keyed: Vec<(u64, u32)> = (0..n as u32)
        .map(|i| ((uniform(seed, u64::from(i)) * (1u64 << 53) as f64) as u64, i))
        .collect();
    if m < n {
        keyed.select_nth_unstable(m);
        keyed.truncate(m);
    }
    let mut out: Vec<u32> = keyed.into_iter().map(|(_, i)| i).collect();
    out.sort_unstable();
    out
}

/// The cloud that a preview subsample was drawn from, as the subsample's pit levels read it
/// ([`ReduceOptions::subsample_of`], [`crate::gamma::subsample_pit_boost`]).
///
/// ```
/// use pitsil_core::{noise::NoiseScale, progressive::SubsampleOf, DVec3};
/// let cloud: Vec<DVec3> = (0..1600).map(|i| DVec3::new((i % 40) as f64, (i / 40) as f64, 0.0)).collect();
/// let of = SubsampleOf::of(&cloud, 100);
/// assert_eq!((of.noise, of.factor), (NoiseScale::of(&cloud), 16.0));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SubsampleOf {
    /// The full cloud's noise at two scales ([`NoiseScale::of`]).
    pub noise: NoiseScale,
    /// Points of the full cloud per point of the subsample (`n / m`, at least 1).
    pub factor: f64,
}

impl SubsampleOf {
    /// The cloud `points`, for a subsample of `m` of its points.
    ///
    /// ```
    /// use pitsil_core::{progressive::SubsampleOf, DVec3};
    /// let cloud = vec![DVec3::ZERO; 50];
    /// assert_eq!(SubsampleOf::of(&cloud, 10).factor, 5.0);
    /// // Never below 1, even for more subsample points than the cloud has.
    /// assert_eq!(SubsampleOf::of(&cloud, 80).factor, 1.0);
    /// ```
    pub fn of(points: &[DVec3], m: usize) -> Self {
        Self::measured(NoiseScale::of(points), points.len(), m)
    }

    /// A cloud of `n` points whose noise is `noise` (measured already), for a subsample of `m`
    /// of its points.
    ///
    /// ```
    /// use pitsil_core::{noise::NoiseScale, progressive::SubsampleOf};
    /// assert_eq!(SubsampleOf::measured(NoiseScale::default(), 1000, 63).factor, 1000.0 / 63.0);
    /// ```
    pub fn measured(noise: NoiseScale, n: usize, m: usize) -> Self {
        SubsampleOf {
            noise,
            factor: (n as f64 / m.max(1) as f64).max(1.0),
        }
    }
}

/// A preview: the reduction of the preview subsample, and its selection in the full cloud.
///
/// ```
/// use pitsil_core::{progressive::reduce_preview, DVec3, ReduceOptions};
/// let pts: Vec<DVec3> = (0..2000)
///     .map(|i| {
///         let t = i as f64 * 2.399963;
///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
///         DVec3::new(r * t.cos(), r * t.sin(), z)
///     })
///     .collect();
/// let p = reduce_preview(&pts, DVec3::new(0.0, 0.0, 5.0), &ReduceOptions::default(), 16).unwrap();
/// assert_eq!(p.subsample.len(), 125);
/// assert_eq!(p.reduction.selected.len(), p.subsample.len());
/// assert!(p.selected_indices.iter().all(|i| p.subsample.binary_search(i).is_ok()));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Preview {
    /// The subsample, as indices into the full cloud, ascending ([`preview_indices`]).
    pub subsample: Vec<u32>,
    /// The reduction of the subsample as a cloud of its own (its indices are positions in
    /// `subsample`; its γv is the one chosen for the subsample).
    pub reduction: Reduction,
    /// The kept points as indices into the full cloud, ascending.
    pub selected_indices: Vec<u32>,
}

impl Preview {
    /// The fraction of the subsample that the preview keeps (0 for an empty cloud), to compare
    /// with the full reduction's kept fraction.
    ///
    /// ```
    /// let p = pitsil_core::progressive::Preview {
    ///     subsample: vec![0, 5, 9, 12],
    ///     reduction: Default::default(),
    ///     selected_indices: vec![5],
    /// };
    /// assert_eq!(p.kept_fraction(), 0.25);
    /// ```
    pub fn kept_fraction(&self) -> f64 {
        if self.subsample.is_empty() {
            0.0
        } else {
            self.selected_indices.len() as f64 / self.subsample.len() as f64
        }
    }
}

/// The preview of the view from `viewpoint`: [`crate::reduce()`] of the subsample
/// [`preview_indices`]`(points.len(), factor, options.seed)` with `options` and
/// [`ReduceOptions::subsample_of`] set to the cloud (so an automatic γv and the levels tied to
/// it are those of the subsample's own density, with pit levels that read the cloud's noise,
/// [`crate::gamma`], "Noise: previews"; the tone draws are the subsample's, by position in it),
/// its selection mapped to indices into `points`.
///
/// A `factor` of 0 or 1 previews the whole cloud (the same selection as [`crate::reduce()`]).
///
/// ```
/// use pitsil_core::{progressive::reduce_preview, DVec3, ReduceOptions};
/// let pts: Vec<DVec3> = (0..16_000)
///     .map(|i| {
///         let t = i as f64 * 2.399963;
///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 16_000.0;
///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
///         DVec3::new(r * t.cos(), r * t.sin(), z)
///     })
///     .collect();
/// let (eye, o) = (DVec3::new(0.0, 0.0, 5.0), ReduceOptions::default());
/// let preview = reduce_preview(&pts, eye, &o, 16).unwrap();
/// assert_eq!(preview.subsample.len(), 1000);
/// assert!(preview.selected_indices.iter().all(|i| preview.subsample.binary_search(i).is_ok()));
/// let full = pitsil_core::reduce(&pts, eye, &o).unwrap();
/// let full_fraction = full.selected_indices.len() as f64 / pts.len() as f64;
/// assert!(preview.kept_fraction() > 0.5 * full_fraction && preview.kept_fraction() < 2.0 * full_fraction);
/// ```
pub fn reduce_preview(
    points: &[DVec3],
    viewpoint: DVec3,
    options: &ReduceOptions,
    factor: usize,
) -> Result<Preview, ReduceError> {
    reduce_preview_with(points, viewpoint, options, factor, &Control::default())
}

/// [`reduce_preview`] under a [`Control`] (progress after each hull, cancellation).
///
/// ```
/// use pitsil_core::{cancel::CancelToken, progressive::reduce_preview_with, reduce::Control, DVec3, ReduceError, ReduceOptions};
/// let pts: Vec<DVec3> = (0..800).map(|i| DVec3::new((i as f64).sin(), (i as f64 * 0.3).cos(), (i % 9) as f64)).collect();
/// let token = CancelToken::new();
/// token.cancel();
/// let control = Control { cancel: Some(&token), ..Control::default() };
/// let r = reduce_preview_with(&pts, DVec3::splat(30.0), &ReduceOptions::default(), 4, &control);
/// assert_eq!(r, Err(ReduceError::Cancelled));
/// ```
pub fn reduce_preview_with(
    points: &[DVec3],
    viewpoint: DVec3,
    options: &ReduceOptions,
    factor: usize,
    control: &Control,
) -> Result<Preview, ReduceError> {
    let subsample = preview_indices(points.len(), factor, options.seed);
    let sub = subsample_points(points, &subsample);
    let options = &with_subsample_of(options, || SubsampleOf::of(points, subsample.len()));
    let reduction = reduce_with(&sub, viewpoint, options, control);
    preview_of(subsample, reduction)
}

/// `options` for a preview subsample of the cloud `of()` (measured only when the pit levels read
/// the noise, see [`SubsampleOf`]).
pub(crate) fn with_subsample_of(options: &ReduceOptions, of: impl FnOnce() -> SubsampleOf) -> ReduceOptions {
    let of = options.reads_noise().then(of);
    options.clone().with_subsample_of(of)
}

/// The points of `points` at the indices `subsample`, in its order.
pub(crate) fn subsample_points(points: &[DVec3], subsample: &[u32]) -> Vec<DVec3> {
    subsample.iter().map(|&i| points[i as usize]).collect()
}

/// The [`Preview`] made of the subsample and its reduction: the selection mapped to indices
/// into the full cloud, and an error about a point of the subsample made to name that point's
/// index in the full cloud.
pub(crate) fn preview_of(
    subsample: Vec<u32>,
    reduction: Result<Reduction, ReduceError>,
) -> Result<Preview, ReduceError> {
    let reduction = reduction.map_err(|e| in_full_cloud(e, &subsample))?;
    let selected_indices = reduction
        .selected_indices
        .iter()
        .map(|&k| subsample[k as usize])
        .collect();
    Ok(Preview {
        subsample,
        reduction,
        selected_indices,
    })
}

/// An error about point `k` of the subsample names point `subsample[k]` of the full cloud.
fn in_full_cloud(e: ReduceError, subsample: &[u32]) -> ReduceError {
    let full = |k: usize| subsample.get(k).map_or(k, |&i| i as usize);
    match e {
        ReduceError::Operator(OperatorError::ImageOutOfRange { index }) => {
            OperatorError::ImageOutOfRange { index: full(index) }.into()
        }
        ReduceError::Operator(OperatorError::Hull(HullError::NonFinite { index })) => {
            OperatorError::Hull(HullError::NonFinite { index: full(index) }).into()
        }
        e => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_full_cloud_points() {
        let mut pts: Vec<DVec3> = (0..64)
            .map(|i| DVec3::new(i as f64, (i * i) as f64, 1.0))
            .collect();
        let sub = preview_indices(pts.len(), 4, 0);
        pts[sub[3] as usize].x = f64::NAN;
        let e = reduce_preview(&pts, DVec3::splat(500.0), &ReduceOptions::default(), 4).unwrap_err();
        assert_eq!(
            e,
            ReduceError::Operator(OperatorError::Hull(HullError::NonFinite {
                index: sub[3] as usize
            }))
        );
    }
}
