//! The cascade's options: γv, the pit and silhouette levels, the seed, range mode, and the
//! cloud a preview subsample was drawn from.

use super::ReduceError;
use crate::progressive::SubsampleOf;

/// One level of the cascade: the divisor `e` (pits) or `s` (silhouettes) and its tone.
///
/// ```
/// use pitsil_core::{Level, ReduceOptions};
/// let o = ReduceOptions::default().with_pit_levels(vec![Level { e: 0.005, tone: 0.8 }]);
/// assert!(o.validate().is_ok());
/// assert!(ReduceOptions::default().with_pit_levels(vec![Level::new(0.01, 1.5)]).validate().is_err());
/// ```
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
///
/// ```
/// use pitsil_core::{reduce::resolve_gamma, DVec3, GammaChoice, ReduceOptions};
/// let pts = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let fixed = ReduceOptions::default().with_gamma_v(GammaChoice::Fixed(-2e-4));
/// assert_eq!(resolve_gamma(&pts, DVec3::splat(3.0), &fixed), -2e-4);
/// assert_eq!(ReduceOptions::default().gamma_v, GammaChoice::Auto);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GammaChoice {
    /// Derived from the angular sampling density seen from the viewpoint ([`crate::gamma`]).
    Auto,
    /// This value (must be < 0).
    Fixed(f64),
}

/// The paper's pit cascade: e = (0.01, 0.002, 0.001), tones (1, 0.5, 0.25).
///
/// ```
/// use pitsil_core::reduce::PAPER_PIT_LEVELS;
/// let e: Vec<f64> = PAPER_PIT_LEVELS.iter().map(|l| l.e).collect();
/// assert_eq!(e, [0.01, 0.002, 0.001]);
/// ```
pub const PAPER_PIT_LEVELS: [Level; 3] = [
    Level::new(0.01, 1.0),
    Level::new(0.002, 0.5),
    Level::new(0.001, 0.25),
];

/// The paper's γv.
///
/// ```
/// use pitsil_core::{reduce::PAPER_GAMMA_V, GammaChoice, ReduceOptions};
/// assert_eq!(ReduceOptions::paper().gamma_v, GammaChoice::Fixed(PAPER_GAMMA_V));
/// ```
pub const PAPER_GAMMA_V: f64 = -1e-5;

/// Default silhouette cascade: TPO exponents `|γv|`, `2|γv|`, `4|γv|` with tones 1, 0.5, 0.25
/// (the paper gives no numbers, only `|γt| ≪ |γp|`). With the automatic γv
/// ([`crate::gamma`]) the first level is a rim of 1–9% of the input whose median `|n·v|` is
/// about half that of the visible set, and it changes little when the cloud is subsampled
/// (`benches/ACCURACY.md`); `s = 1` is the thinnest rim the `s ≤ 1` range allows.
///
/// ```
/// use pitsil_core::{reduce::DEFAULT_SIL_LEVELS, ReduceOptions};
/// assert_eq!(ReduceOptions::default().sil_levels, DEFAULT_SIL_LEVELS);
/// ```
pub const DEFAULT_SIL_LEVELS: [Level; 3] =
    [Level::new(1.0, 1.0), Level::new(0.5, 0.5), Level::new(0.25, 0.25)];

/// Options of [`reduce`](crate::reduce()), with builder-style setters.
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
    /// The cloud being reduced is a preview subsample of a larger cloud, this one: with the
    /// automatic γv its pit levels read that cloud's noise
    /// ([`crate::gamma::noise_aware_options_with`]). [`crate::progressive::reduce_preview`] and
    /// [`CloudReducer::preview`](super::CloudReducer::preview) set it; `None` by default.
    pub subsample_of: Option<SubsampleOf>,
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
            subsample_of: None,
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
    ///
    /// ```
    /// use pitsil_core::{GammaChoice, ReduceOptions};
    /// let o = ReduceOptions::default().with_gamma_v(GammaChoice::Fixed(-1e-4));
    /// assert_eq!(o.gamma_v, GammaChoice::Fixed(-1e-4));
    /// ```
    pub fn with_gamma_v(mut self, g: GammaChoice) -> Self {
        self.gamma_v = g;
        self
    }
    /// Sets the pit levels.
    ///
    /// ```
    /// use pitsil_core::{Level, ReduceOptions};
    /// let o = ReduceOptions::default().with_pit_levels(vec![Level::new(0.01, 1.0)]);
    /// assert_eq!(o.pit_levels.len(), 1);
    /// ```
    pub fn with_pit_levels(mut self, l: Vec<Level>) -> Self {
        self.pit_levels = l;
        self
    }
    /// Sets the silhouette levels.
    ///
    /// ```
    /// use pitsil_core::ReduceOptions;
    /// let no_silhouettes = ReduceOptions::default().with_sil_levels(vec![]);
    /// assert!(no_silhouettes.sil_levels.is_empty() && no_silhouettes.validate().is_ok());
    /// ```
    pub fn with_sil_levels(mut self, l: Vec<Level>) -> Self {
        self.sil_levels = l;
        self
    }
    /// Sets the seed.
    ///
    /// ```
    /// use pitsil_core::ReduceOptions;
    /// assert_eq!(ReduceOptions::default().with_seed(7).seed, 7);
    /// ```
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Sets range-data mode.
    ///
    /// ```
    /// use pitsil_core::ReduceOptions;
    /// assert!(ReduceOptions::default().with_range(true).range);
    /// ```
    pub fn with_range(mut self, range: bool) -> Self {
        self.range = range;
        self
    }
    /// Enables or disables parallel levels.
    ///
    /// ```
    /// use pitsil_core::ReduceOptions;
    /// assert!(!ReduceOptions::default().with_parallel(false).parallel);
    /// ```
    pub fn with_parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// Sets the cloud that the reduced points are a preview subsample of (for a subsample
    /// held apart from its cloud, such as in another worker; [`crate::progressive`]).
    ///
    /// ```
    /// use pitsil_core::{noise::NoiseScale, progressive::SubsampleOf, ReduceOptions};
    /// let of = SubsampleOf { noise: NoiseScale { ratio: 0.02, coarse_ratio: 0.015 }, factor: 16.0 };
    /// assert_eq!(ReduceOptions::default().with_subsample_of(Some(of)).subsample_of, Some(of));
    /// // A subsample has at most as many points as its cloud.
    /// let bad = SubsampleOf { factor: 0.5, ..of };
    /// assert!(ReduceOptions::default().with_subsample_of(Some(bad)).validate().is_err());
    /// ```
    pub fn with_subsample_of(mut self, of: Option<SubsampleOf>) -> Self {
        self.subsample_of = of;
        self
    }

    /// Whether the pit levels read the cloud's noise: an automatic γv and at least one pit level.
    pub(crate) fn reads_noise(&self) -> bool {
        self.gamma_v == GammaChoice::Auto && !self.pit_levels.is_empty()
    }

    /// Checks every parameter: γv < 0, 0 < e, s ≤ 1, 0 ≤ tone ≤ 1, at most 255 levels each, and
    /// for a subsample a factor of at least 1 and a noise of finite numbers not below 0.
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
        if let Some(of) = &self.subsample_of {
            let [r, c, f] = [of.noise.ratio, of.noise.coarse_ratio, of.factor];
            if !(of.noise.is_valid() && f.is_finite() && f >= 1.0) {
                return Err(ReduceError::BadOption(format!(
                    "a subsample's cloud needs a noise of two finite numbers not below 0 and a factor of at least 1, got noise [{r}, {c}] and factor {f}"
                )));
            }
        }
        Ok(())
    }
}
