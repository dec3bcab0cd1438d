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
mod distinct;
mod reducer;

pub use reducer::CloudReducer;

use crate::cancel::CancelToken;
use crate::gamma::auto_gamma_with;
use crate::hull::direction_order;
use crate::inversion::Inversion;
use crate::noise::NoiseScale;
use crate::operators::{OperatorContext, OperatorError};
use crate::rng::uniform;
use crate::HullError;
use glam::DVec3;
use std::fmt;

/// One level of the cascade: the divisor `e` (pits) or `s` (silhouettes) and its tone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    /// Divisor of γv: pits use `γv / e`, silhouettes `−γv / s`; `0 < e ≤ 1`.
    pub e: f64,
    /// Fraction of this level's points kept, `0 ≤ tone ≤ 1`.
    pub tone: f64,
}

impl Level {
    /// A level with divisor `e` and tone `tone`.
    ///
    /// ```
    /// let l = pitsil_core::Level::new(0.01, 1.0);
    /// assert_eq!(l.e, 0.01);
    /// ```
    pub const fn new(e: f64, tone: f64) -> Self {
        Level { e, tone }
    }
}

/// How γv is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GammaChoice {
    /// Derived from the angular sampling density seen from the viewpoint ([`crate::gamma`]).
    Auto,
    /// This value (must be < 0).
    Fixed(f64),
}

/// The paper's pit cascade: e = (0.01, 0.002, 0.001), tones (1, 0.5, 0.25).
pub const PAPER_PIT_LEVELS: [Level; 3] = [
    Level::new(0.01, 1.0),
    Level::new(0.002, 0.5),
    Level::new(0.001, 0.25),
];

/// The paper's γv.
pub const PAPER_GAMMA_V: f64 = -1e-5;

/// Default silhouette cascade: TPO exponents `|γv|`, `2|γv|`, `4|γv|` with tones 1, 0.5, 0.25
/// (the paper gives no numbers, only `|γt| ≪ |γp|`). With the automatic γv
/// ([`crate::gamma`]) the first level is a rim of 1–9% of the input whose median `|n·v|` is
/// about half that of the visible set, and it changes little when the cloud is subsampled
/// (`benches/ACCURACY.md`); `s = 1` is the thinnest rim the `s ≤ 1` range allows.
pub const DEFAULT_SIL_LEVELS: [Level; 3] =
    [Level::new(1.0, 1.0), Level::new(0.5, 0.5), Level::new(0.25, 0.25)];

/// Options of [`reduce`], with builder-style setters.
///
/// ```
/// use pitsil_core::{GammaChoice, Level, ReduceOptions};
/// let o = ReduceOptions::default()
///     .with_gamma_v(GammaChoice::Fixed(-1e-4))
///     .with_seed(3)
///     .with_pit_levels(vec![Level::new(0.01, 1.0)]);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ReduceOptions {
    /// γv of the visible set (`Auto` by default).
    pub gamma_v: GammaChoice,
    /// Pit levels (e_j, tone_j).
    pub pit_levels: Vec<Level>,
    /// Silhouette levels (s_j, tone_j).
    pub sil_levels: Vec<Level>,
    /// Seed of the per-point draws.
    pub seed: u64,
    /// Range-data mode: `V = P` (one scan from one sensor at the viewpoint).
    pub range: bool,
    /// Run the independent level hulls in parallel (needs the `parallel` feature; same result).
    pub parallel: bool,
}

impl Default for ReduceOptions {
    fn default() -> Self {
        ReduceOptions {
            gamma_v: GammaChoice::Auto,
            pit_levels: PAPER_PIT_LEVELS.to_vec(),
            sil_levels: DEFAULT_SIL_LEVELS.to_vec(),
            seed: 0,
            range: false,
            parallel: true,
        }
    }
}

impl ReduceOptions {
    /// The paper's literal settings: γv = −1e−5, its pit cascade, the default silhouettes.
    ///
    /// ```
    /// let o = pitsil_core::ReduceOptions::paper();
    /// assert_eq!(o.gamma_v, pitsil_core::GammaChoice::Fixed(-1e-5));
    /// ```
    pub fn paper() -> Self {
        ReduceOptions {
            gamma_v: GammaChoice::Fixed(PAPER_GAMMA_V),
            ..Default::default()
        }
    }
    /// Sets γv.
    pub fn with_gamma_v(mut self, g: GammaChoice) -> Self {
        self.gamma_v = g;
        self
    }
    /// Sets the pit levels.
    pub fn with_pit_levels(mut self, l: Vec<Level>) -> Self {
        self.pit_levels = l;
        self
    }
    /// Sets the silhouette levels.
    pub fn with_sil_levels(mut self, l: Vec<Level>) -> Self {
        self.sil_levels = l;
        self
    }
    /// Sets the seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Sets range-data mode.
    pub fn with_range(mut self, range: bool) -> Self {
        self.range = range;
        self
    }
    /// Enables or disables parallel levels.
    pub fn with_parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// Checks every parameter: γv < 0, 0 < e, s ≤ 1, 0 ≤ tone ≤ 1, at most 255 levels each.
    ///
    /// ```
    /// use pitsil_core::{Level, ReduceOptions};
    /// let bad = ReduceOptions::default().with_pit_levels(vec![Level::new(2.0, 1.0)]);
    /// assert!(bad.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), ReduceError> {
        if let GammaChoice::Fixed(g) = self.gamma_v {
            if !(g < 0.0 && g.is_finite()) {
                return Err(ReduceError::BadOption(format!(
                    "gamma-v must be a finite number < 0, got {g}"
                )));
            }
        }
        for (kind, levels) in [("pit", &self.pit_levels), ("silhouette", &self.sil_levels)] {
            if levels.len() > 255 {
                return Err(ReduceError::BadOption(format!(
                    "at most 255 {kind} levels, got {}",
                    levels.len()
                )));
            }
            for (j, l) in levels.iter().enumerate() {
                if !(l.e > 0.0 && l.e <= 1.0) {
                    return Err(ReduceError::BadOption(format!(
                        "{kind} level {} has divisor {}; it must satisfy 0 < e <= 1",
                        j + 1,
                        l.e
                    )));
                }
                if !(0.0..=1.0).contains(&l.tone) {
                    return Err(ReduceError::BadOption(format!(
                        "{kind} level {} has tone {}; it must satisfy 0 <= tone <= 1",
                        j + 1,
                        l.tone
                    )));
                }
            }
        }
        Ok(())
    }
}

/// Why [`reduce`] failed.
#[derive(Clone, Debug, PartialEq)]
pub enum ReduceError {
    /// An option is out of range (bad input).
    BadOption(String),
    /// An operator failed (degenerate or non-finite input, or an internal hull failure).
    Operator(OperatorError),
    /// The [`CancelToken`] of the [`Control`] was cancelled: the view is no longer wanted.
    Cancelled,
}

impl fmt::Display for ReduceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReduceError::BadOption(m) => write!(f, "{m}"),
            ReduceError::Operator(e) => write!(f, "{e}"),
            ReduceError::Cancelled => write!(f, "cancelled"),
        }
    }
}

impl std::error::Error for ReduceError {}

impl From<OperatorError> for ReduceError {
    fn from(e: OperatorError) -> Self {
        ReduceError::Operator(e)
    }
}

/// The result of [`reduce`]: per-point labels and the selection.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Reduction {
    /// γv actually used (the automatic choice when `Auto`).
    pub gamma_v: f64,
    /// Point i is in `V` (always true in range mode).
    pub visible: Vec<bool>,
    /// Smallest j (1-based) whose pit set holds point i, 0 if none.
    pub pit_level: Vec<u8>,
    /// Smallest j (1-based) whose silhouette set holds point i, 0 if none.
    pub sil_level: Vec<u8>,
    /// Point i is kept.
    pub selected: Vec<bool>,
    /// Indices of the kept points, ascending.
    pub selected_indices: Vec<u32>,
    /// Size of each pit level's set (before tones).
    pub pit_counts: Vec<usize>,
    /// Size of each silhouette level's set (before tones).
    pub sil_counts: Vec<usize>,
    /// Kept points per pit level (points counted at each level whose tone admits them).
    pub pit_kept: Vec<usize>,
    /// Kept points per silhouette level.
    pub sil_kept: Vec<usize>,
}

impl Reduction {
    /// Number of points in `V`.
    pub fn visible_count(&self) -> usize {
        self.visible.iter().filter(|&&v| v).count()
    }
}

/// One hull of the cascade after `V` is known.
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

/// `V` as a mask: `HPR_γv(P)`, or every point in range mode.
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
    if options.range {
        return Ok(vec![true; points.len()]);
    }
    let order = direction_order(points, viewpoint);
    let inversion = Inversion::Exponential { gamma: gamma_v };
    let v = ctx.hull_of_images_ordered(points, viewpoint, inversion, Some(&order))?;
    let mut mask = vec![false; points.len()];
    for i in v {
        mask[i as usize] = true;
    }
    Ok(mask)
}

/// Runs one job: the indices (into `points`, ascending) of its operator's hull set.
/// `visible` is `V` from [`visible_mask`]; silhouette jobs take their hull of `V` only. Pit jobs
/// use the exponents [`reduce()`] uses (with the automatic γv, capped for a noisy cloud by
/// [`crate::gamma::noise_aware_options`]), so [`combine`] of every job's set equals `reduce`.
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

/// Combines `V` and the jobs' hull sets (in [`cascade_jobs`] order) into labels and the selection.
///
/// ```
/// use pitsil_core::{reduce::combine, ReduceOptions, Level};
/// let o = ReduceOptions::default().with_pit_levels(vec![Level::new(0.5, 1.0)]).with_sil_levels(vec![]);
/// // Three visible points; the pit hull keeps point 0, so points 1 and 2 are pits.
/// let r = combine(&o, -1e-4, vec![true, true, true, false], &[vec![0]]);
/// assert_eq!(r.pit_level, vec![0, 1, 1, 0]);
/// assert_eq!(r.selected_indices, vec![1, 2]);
/// ```
pub fn combine(options: &ReduceOptions, gamma_v: f64, visible: Vec<bool>, sets: &[Vec<u32>]) -> Reduction {
    let members = SetMembers::new(visible.len(), sets.iter().map(Vec::as_slice));
    combine_with(options, gamma_v, visible, |i| members.row(i))
}

/// Which of a few sets of indices below `len` hold each index: one bit per set, the bits of an
/// index side by side (one byte per index for up to 8 sets: the cascade's 6 hulls).
pub(crate) struct SetMembers {
    bytes: usize,
    bits: Vec<u8>,
}

impl SetMembers {
    /// The members of each of `sets` (indices at or above `len` are ignored).
    pub(crate) fn new<'a>(len: usize, sets: impl ExactSizeIterator<Item = &'a [u32]>) -> Self {
        let bytes = sets.len().div_ceil(8).max(1);
        let mut bits = vec![0u8; len * bytes];
        for (j, set) in sets.enumerate() {
            for &i in set {
                if let Some(b) = bits.get_mut(i as usize * bytes + j / 8) {
                    *b |= 1 << (j % 8);
                }
            }
        }
        SetMembers { bytes, bits }
    }

    /// The membership bits of index `i`: set `j` holds it when bit `j % 8` of byte `j / 8` is
    /// set.
    #[inline]
    pub(crate) fn row(&self, i: usize) -> &[u8] {
        &self.bits[i * self.bytes..(i + 1) * self.bytes]
    }
}

/// [`combine`] with the sets given by `row(i)`: point `i`'s [`SetMembers::row`] (bit `j` for
/// the hull set of job `j`, in [`cascade_jobs`] order). The points are combined in index
/// ranges, on the thread pool when `options.parallel`, with the same result.
fn combine_with<'m>(
    options: &ReduceOptions,
    gamma_v: f64,
    visible: Vec<bool>,
    row: impl Fn(usize) -> &'m [u8] + Sync + Send,
) -> Reduction {
    let n = visible.len();
    let jobs = cascade_jobs(options);
    let mut out = Reduction {
        gamma_v,
        pit_level: vec![0; n],
        sil_level: vec![0; n],
        selected: vec![false; n],
        ..Default::default()
    };
    let tones: Vec<f64> = jobs
        .iter()
        .map(|job| match *job {
            CascadeJob::Pit(j) => options.pit_levels[j].tone,
            CascadeJob::Sil(j) => options.sil_levels[j].tone,
        })
        .collect();
    // Per range: how many points each job's level counts, and how many of them it keeps. A
    // visible point's sets and draw (coin tosses) decide no branch: it takes the same path
    // through every job.
    let tallies = crate::parallel::for_chunks3(
        (&mut out.pit_level, &mut out.sil_level, &mut out.selected),
        options.parallel,
        |start, pit, sil, selected| {
            let mut tally = vec![[0usize; 2]; jobs.len()];
            for k in 0..pit.len() {
                let i = start + k;
                if !visible[i] {
                    continue;
                }
                let draw = uniform(options.seed, i as u64);
                let bits = row(i);
                let (mut pit_label, mut sil_label, mut keep) = (0u8, 0u8, false);
                for (jk, job) in jobs.iter().enumerate() {
                    // In this job's level: not in its hull set.
                    let level = bits[jk / 8] >> (jk % 8) & 1 == 0;
                    let kept = level & (draw <= tones[jk]);
                    tally[jk][0] += usize::from(level);
                    tally[jk][1] += usize::from(kept);
                    keep |= kept;
                    // The label is the first level that holds the point.
                    let (label, j) = match *job {
                        CascadeJob::Pit(j) => (&mut pit_label, j),
                        CascadeJob::Sil(j) => (&mut sil_label, j),
                    };
                    *label = if level & (*label == 0) {
                        (j + 1) as u8
                    } else {
                        *label
                    };
                }
                pit[k] = pit_label;
                sil[k] = sil_label;
                selected[k] = keep;
            }
            tally
        },
    );
    let sum = |jk: usize, what: usize| tallies.iter().map(|t| t[jk][what]).sum::<usize>();
    for (jk, job) in jobs.iter().enumerate() {
        let (counts, kept) = match job {
            CascadeJob::Pit(_) => (&mut out.pit_counts, &mut out.pit_kept),
            CascadeJob::Sil(_) => (&mut out.sil_counts, &mut out.sil_kept),
        };
        counts.push(sum(jk, 0));
        kept.push(sum(jk, 1));
    }
    out.selected_indices = crate::hull::compact_mask(&out.selected);
    out.visible = visible;
    out
}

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
