//! Automatic choice of γv from the cloud's angular sampling density as seen from the viewpoint.
//!
//! # Why a fixed γv fails
//!
//! HPR maps every point to `F(p) = u·r^γ` (`u` the unit direction from `C`, `r = ‖p − C‖`), so the
//! images of all points lie near the unit sphere, at radius `ρ = e^{γ ln r} ≈ 1 − |γ| ln r`. A
//! point is kept when its image is a vertex of `conv(F(P) ∪ {C})`.
//!
//! * **False positives (hidden points kept).** Take front-surface samples with angular spacing
//!   `δ` (radians between neighbouring directions). Between them the hull is made of flat facets,
//!   which cut below the sphere of the front images by a sagitta of order `δ²/8`. A back point
//!   behind that surface, at a log-depth gap `Δ = ln(r_back / r_front)`, is pulled inside by
//!   `|γ|·Δ` only; it is hidden by the facets only when `|γ|·Δ ≳ δ²/8`. So every back point with
//!   `Δ < δ²/(8|γ|)` leaks into the visible set. Such points sit along the silhouettes (where
//!   front and back surfaces meet and `Δ → 0`) and in thin parts; the leaking band grows like
//!   `(δ²/|γ|)²`. With the paper's `γ = −1e−5` and a 36k-point bunny seen from 2.5 diagonals
//!   (`δ ≈ 1.7e−3`, `Δ` up to ~0.2), the band covers most of the back side.
//! * **False negatives (visible points dropped).** The image surface of a front surface with
//!   log-depth `g(θ)` is locally convex only while `g'' > −1/|γ|`: concave places sharper than
//!   `~|γ|·r` in radius of curvature, and small-scale roughness, are dropped. This grows with
//!   `|γ|` and does not depend on the sampling.
//!
//! So `|γ|` must scale with the sampling density of the *front* surface in direction space, with
//! an exponent below 2 because the concavity loss pushes the best value down as `|γ|` grows.
//!
//! # The estimate
//!
//! 1. Directions `u_i = (p_i − C)/‖p_i − C‖` are put on a cube map whose central face looks along
//!    the mean direction, and binned into square cells of side `h` (gnomonic coordinates), with
//!    `h` adjusted so that occupied cells hold [`POINTS_PER_CELL`] points on average.
//! 2. The solid angle covered is `Ω = Σ_occupied h² (1 + x² + y²)^{−3/2}` (exact area element of
//!    the gnomonic map at the cell centre).
//! 3. A depth buffer per cell counts the front layer: the points whose distance is within a factor
//!    `1 + α·h_θ` of the cell's nearest one (`h_θ` the cell's angular size, `α =`
//!    [`FRONT_SLOPE`], i.e. surfaces up to ~63° from facing the viewer count as front). This count
//!    `n_f` follows the ray-cast visible count within ~20% on the benchmark meshes.
//! 4. The front angular spacing is `δ = √(Ω / n_f)`, the log-depth range is
//!    `D = ln(r_max / r_min)` over all points, and
//!
//!    `γv = −K · δ^{5/3} · D^{−1/2}`, with `K =` [`AUTO_K`] `= 3.2`,
//!
//!    `D` clamped to [[`DEPTH_RANGE_MIN`], [`DEPTH_RANGE_MAX`]] (the range the fit covers) and
//!    γv clamped to [[`GAMMA_MIN`], [`GAMMA_MAX`]].
//!
//! **Why `D`.** Both error mechanisms above scale like `1/r` when the same cloud is seen from
//! farther away: the leak bound `|γ| ≳ δ²/(8Δ)` has `δ ∝ 1/r` and `Δ ∝ 1/r`, the concavity bound
//! (radius below `|γ|·r` dropped) is `|γ| ∝ 1/r` for a fixed shape. `δ^{5/3}` alone falls like
//! `r^{−5/3}`, too strong near the cloud and too weak far from it (at 1.5 diagonals it keeps
//! only 70–80% of the visible points of the maxplanck and rocker meshes, at 5 diagonals it leaks
//! on the rocker arm's thin parts). `D ∝ 1/r` too, and it measures the depth gaps `Δ` of the leak
//! bound where the view looks along a long axis (large `D`, deep gaps: a weaker γ suffices) or
//! across a flat part (small `D`, shallow gaps behind thin parts: a stronger γ is needed), so
//! `D^{−1/2}` brings the distance scaling to `r^{−7/6}`, near `1/r`, and keeps the density
//! exponent 5/3 (`D` does not depend on the sampling).
//!
//! **Fit.** `K` and the exponents were fitted on the F1 of the dense γ grid `−10^(−6+k/4)`,
//! `k = 0…16`, against ray-cast ground truth, from 78 viewpoints per mesh (the 26 directions to
//! the faces, edges and corners of a cube, at 1.5, 2.5 and 5 bounding-box diagonals), on 9 meshes
//! (10k–134k vertices) and a random quarter of each: 1404 cases
//! (`visibility_accuracy --extended --full-grid --csv`, `--fraction 0.25`; `benches/ACCURACY.md`).
//! Over the exponents of `δ` (1.25–2), `Ω` (−1–0) and `D` (−1–1), the best counts of cases within
//! 0.02 F1 of the grid's best lie at a `δ` exponent of 1.5–1.75 and a `D` exponent of −1/3 to
//! −5/6, with no gain from an `Ω` term. With `δ^{5/3}`: `D^{−1/2}`, `K = 3.2` puts 1354 of the
//! 1404 cases within 0.02 (F1 interpolated on the grid; worst −0.075) and every standard view of
//! the full meshes; `D^{−2/3}` reaches 1358 (`K = 2.7`) but misses two standard views; `K` from
//! 3.0 to 3.4 gives 1339–1356. `δ^{5/3}` alone reaches 1267 at best.
//!
//! A global estimate of this kind does not capture everything: from some viewpoints (the
//! maxplanck bust from below and nefertiti from behind, at 1.5 diagonals) the best γ is 3–5 times
//! off what `δ` and `D` predict, and those views stay below the 0.02 target
//! (`benches/ACCURACY.md`, "Visibility accuracy from 78 viewpoints").
//!
//! The cost is O(n log n) (a few sorts of `n` cell keys); the result is deterministic and
//! invariant to the order of the points.
//!
//! # Noise: the pit exponents
//!
//! With the automatic γv the pit levels use fixed exponents (`crate::reduce::AUTO_PIT_GAMMA`):
//! what they remove, concavities of radius below ~`|γp|·r`, does not depend on the sampling.
//! Scanner noise breaks this. Take front samples at spacing `s` with depth noise `σ`; a point
//! whose depth exceeds its neighbours' by `ε` has its image pulled inside the hull of their
//! images by `|γ|·ε/r`, while the sphere of images bulges out between neighbours by only
//! `~(s/r)²/2`. So HPR with exponent `γ` drops every point lying more than
//! `ε* = s² / (2·r·|γ|)` behind its neighbours: noise reads as concavity once `ε*` is a small
//! multiple of `σ`. γv is small (`ε*` stays several `σ` on the scans here), but the pit exponents
//! are 100–1000 times larger: on a 1M-point dragon with `σ` = 0.02% of the diagonal, `ε*/σ` is
//! ~0.02 for the first pit level and nearly all of `V` becomes pit (kept 35%, uniform stipple),
//! while a 16x sparser subsample of it (`s` four times larger, `ε*/σ` 16 times larger) keeps 28%.
//!
//! With `s ≈ δ·r` (front spacing `δ` in angle, as above) and `ρ = σ/s` the cloud's
//! noise-to-spacing ratio ([`crate::noise`]), `ε*/σ = δ / (2·|γ|·ρ)`. Holding it at a fixed
//! level once noise dominates makes the noise pits of any two densities of one scan alike, so
//! the pit exponents are capped:
//!
//! `|γp| ≤ K·δ/ρ`, `K =` [`NOISE_PIT_K`] `= 0.1` (`ε*/σ ≥ 1/(2K) = 5`),
//!
//! applied as one factor on all pit levels (set by the weakest one, so the levels keep their
//! ratios); `δ` is recovered from the density γ (`δ = (|γv|·w/7)^{3/5}`, `w` the noise
//! divisor of the next section, [`REFERENCE_K`]: the value of
//! `K·D^{−1/2}` at the standard benchmark views). `ρ` is measured by local quadric
//! fits of 16 nearest neighbours (a plane fit reads the curvature of coarse clean meshes as
//! noise). With `K = 0.15` (3.3σ) the 16x sparser subsample of the noisy 1M-point armadillo
//! (`ρ` = 0.072) would keep 30.6%, above the paper's range; with `K = 0.1` it keeps 27.4% and the dense
//! cloud 23.4%. On clean meshes the cap binds mildly: `K·δ/ρ` is at least 2.1e−3 against the
//! first level's 3e−3 (armadillo-15k, elephant-20k, nefertiti-50k and the dragons from some of
//! the standard views), so their pits shrink by at most 30%; on the noisy 1M-point dragon
//! (`ρ` = 0.20) the pit exponents shrink ~17-fold. The noise also weakens γv itself (next
//! section); the cap is computed from the density γ, before that.
//!
//! # Noise: γv
//!
//! On noisy samples the best γ is weaker than the density formula above gives: noise dips are
//! dropped from `V` (recall falls) before the leaks behind thin parts are stopped. With the noise
//! part `ρ_n` of the noise ratio ([`crate::noise::NoiseScale::noise_part`]: the part of the
//! residual that does not grow with the spacing, 0 on clean meshes), the automatic γv is
//!
//! `γv = γ_density / w(ρ_n)`, `w` = 1 up to `ρ_n = 0.05`, rising linearly to 1.4 at
//! `ρ_n = 0.09`, 1.4 beyond ([`noise_weakening`], [`NOISE_GAMMA_RAMP`],
//! [`NOISE_GAMMA_WEAKENING`]):
//!
//! the benchmark meshes sampled at 200k points with σ = 0.02% of the diagonal (`ρ_n` ≈ 0.1)
//! and at 1M points (`ρ_n` ≈ 0.2) get γv 0.71 times the density value; clean meshes, and the
//! scanned nefertiti bust (`ρ_n` = 0.047, whose best γ is not weaker), keep it. Fitted on the
//! dense γ grid of the extended benchmark (`visibility_accuracy --extended --full-grid --csv`,
//! F1 interpolated between grid values): on the 780 noisy 200k-point cases it puts 771 within
//! 0.02 F1 of the best fixed γ against 751 without it (worst −0.028 against −0.046), the 780
//! clean cases unchanged (767). A factor that keeps growing with `ρ_n` (`1 + A·ρ_n`) does no
//! better at 200k and goes too far at 1M (the elephant's best γ is near the density value
//! there). On these noisy samples, which all saturate the ramp, the best uniform factor (0.7)
//! does as well; what the noise part adds is that clean clouds keep the density value (0.7 on the
//! clean cases too would cost them). The best factor differs per mesh (the smooth busts and the
//! rocker arm want 0.6, the elephant and the dragons 1), which a global estimate does not see;
//! without the floor, two more clean nefertiti views miss.
//! The pit cap (previous section) undoes the factor to recover `δ`.
//!
//! ```
//! use pitsil_core::{gamma::auto_gamma, DVec3};
//! // 20,000 points on a unit sphere seen from 5 units away.
//! let pts: Vec<DVec3> = (0..20_000)
//!     .map(|i| {
//!         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 20_000.0;
//!         let t = i as f64 * 2.399963;
//!         let r = (1.0 - z * z).sqrt();
//!         DVec3::new(r * t.cos(), r * t.sin(), z)
//!     })
//!     .collect();
//! let g = auto_gamma(&pts, DVec3::new(0.0, 0.0, 5.0));
//! assert!(g < -1e-4 && g > -1e-3, "{g}");
//! // Four times the points: the spacing halves and |γ| drops by about 2^(5/3).
//! let dense: Vec<DVec3> = (0..80_000)
//!     .map(|i| {
//!         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 80_000.0;
//!         let t = i as f64 * 2.399963;
//!         let r = (1.0 - z * z).sqrt();
//!         DVec3::new(r * t.cos(), r * t.sin(), z)
//!     })
//!     .collect();
//! let ratio = g / auto_gamma(&dense, DVec3::new(0.0, 0.0, 5.0));
//! assert!((ratio - 2f64.powf(5.0 / 3.0)).abs() < 0.5, "{ratio}");
//! // Degenerate input does not panic.
//! assert!(auto_gamma(&[], DVec3::ZERO) < 0.0);
//! assert!(auto_gamma(&[DVec3::ONE; 10], DVec3::ONE) < 0.0);
//! ```

use crate::noise::NoiseScale;
use crate::reduce::{GammaChoice, ReduceOptions, AUTO_PIT_GAMMA};
use glam::DVec3;

/// The constant `K` of `γv = −K·δ^{5/3}·D^{−1/2}`.
pub const AUTO_K: f64 = 3.2;

/// The exponent of the angular spacing `δ` in `γv = −K·δ^{5/3}·D^{−1/2}`.
pub const AUTO_EXPONENT: f64 = 5.0 / 3.0;

/// The exponent of the log-depth range `D` in `γv = −K·δ^{5/3}·D^{−1/2}`.
pub const DEPTH_EXPONENT: f64 = 0.5;

/// Smallest log-depth range `D` used by the formula (smaller ranges are raised to it).
pub const DEPTH_RANGE_MIN: f64 = 0.05;

/// Largest log-depth range `D` used by the formula (larger ranges are lowered to it).
pub const DEPTH_RANGE_MAX: f64 = 1.0;

/// `K·D^{−1/2}` at the benchmark's standard views (`D ≈ 0.2`): the constant that turns an
/// automatic γv back into the front spacing it stands for, `δ = (|γv| / 7)^{3/5}`, in the noise
/// cap of the pit exponents.
pub const REFERENCE_K: f64 = 7.0;

/// Most negative γv that [`auto_gamma`] returns.
pub const GAMMA_MIN: f64 = -1e-1;

/// Least negative γv that [`auto_gamma`] returns.
pub const GAMMA_MAX: f64 = -1e-6;

/// γv returned when fewer than 4 points differ from the viewpoint (no hull can be built anyway).
pub const GAMMA_FALLBACK: f64 = -1e-4;

/// Target mean number of points per occupied direction cell.
pub const POINTS_PER_CELL: f64 = 16.0;

/// A point is in its cell's front layer when its distance is within `1 + FRONT_SLOPE·h_θ` of the
/// cell's nearest point (`h_θ` the cell's angular size).
pub const FRONT_SLOPE: f64 = 2.0;

/// The noise parts `ρ_n` between which the noise weakening of the automatic γv ramps up
/// (none below the first, [`NOISE_GAMMA_WEAKENING`] above the second).
pub const NOISE_GAMMA_RAMP: (f64, f64) = (0.05, 0.09);

/// The largest divisor of the automatic γv for noise (see the module documentation).
pub const NOISE_GAMMA_WEAKENING: f64 = 1.4;

/// The divisor of the automatic γv for the noise of `noise`: 1 up to `ρ_n = 0.05`, rising
/// linearly to [`NOISE_GAMMA_WEAKENING`] at `ρ_n = 0.09` ([`NOISE_GAMMA_RAMP`]), constant beyond
/// (see the module documentation).
///
/// ```
/// use pitsil_core::{gamma::noise_weakening, noise::NoiseScale};
/// assert_eq!(noise_weakening(&NoiseScale { ratio: 0.03, coarse_ratio: 0.01 }), 1.0);
/// assert_eq!(noise_weakening(&NoiseScale { ratio: 0.2, coarse_ratio: 0.06 }), 1.4);
/// let w = noise_weakening(&NoiseScale { ratio: 0.07, coarse_ratio: 0.02 });
/// assert!((w - 1.2).abs() < 1e-12, "{w}");
/// ```
pub fn noise_weakening(noise: &NoiseScale) -> f64 {
    let (lo, hi) = NOISE_GAMMA_RAMP;
    let t = ((noise.noise_part() - lo) / (hi - lo)).clamp(0.0, 1.0);
    1.0 + (NOISE_GAMMA_WEAKENING - 1.0) * t
}

/// The constant `K` of the noise cap on the pit exponents, `|γp| ≤ K·δ/ρ` for the weakest
/// level: it drops no point for lying less than `1/(2K) = 5 σ` behind its neighbours (the
/// stronger levels keep their ratios to it, so the paper's strongest, ten times the weakest,
/// can drop points `0.5 σ` behind).
pub const NOISE_PIT_K: f64 = 0.1;

/// Factor on the automatic pit exponents (weakest level `weakest_pit`, < 0) for a cloud of
/// noise-to-spacing ratio `rho` whose density γ ([`density_gamma`]) is `density`:
/// `min(1, K·δ / (ρ·|γp|))` with `δ = (|density|/`[`REFERENCE_K`]`)^(3/5)` the front angular spacing and `K =` [`NOISE_PIT_K`] (see the module
/// documentation).
///
/// ```
/// use pitsil_core::gamma::pit_noise_scale;
/// // A clean cloud (ρ ≈ 0.02) keeps its pit exponents.
/// assert_eq!(pit_noise_scale(0.02, -1e-4, -3e-3), 1.0);
/// // A dense noisy scan (ρ = 0.2) gets them an order of magnitude weaker.
/// let s = pit_noise_scale(0.2, -1.2e-5, -3e-3);
/// assert!(s > 0.03 && s < 0.15, "{s}");
/// ```
pub fn pit_noise_scale(rho: f64, density: f64, weakest_pit: f64) -> f64 {
    let delta = (density.abs() / REFERENCE_K).powf(1.0 / AUTO_EXPONENT);
    let cap = NOISE_PIT_K * delta / rho;
    if cap.is_finite() && cap < weakest_pit.abs() {
        cap / weakest_pit.abs()
    } else {
        1.0
    }
}

/// `options` with noise-aware pit levels when γv is automatic (`gamma_v` the value
/// [`auto_gamma`] gave): every pit exponent is multiplied by [`pit_noise_scale`] (the divisors
/// are divided by it), with `ρ` and the density γ from [`NoiseScale::of`]`(points)`. A fixed γv
/// (the paper's literal cascade) is left alone, and so are clean clouds.
///
/// ```
/// use pitsil_core::{gamma::noise_aware_options, DVec3, ReduceOptions};
/// let flat: Vec<DVec3> = (0..10_000).map(|i| DVec3::new((i % 100) as f64, (i / 100) as f64, 0.0)).collect();
/// let o = ReduceOptions::default();
/// assert_eq!(noise_aware_options(&flat, &o, -1e-4), o);
/// ```
pub fn noise_aware_options(points: &[DVec3], options: &ReduceOptions, gamma_v: f64) -> ReduceOptions {
    noise_aware_options_with(|| NoiseScale::of(points), options, gamma_v)
}

/// [`noise_aware_options`] with the cloud's [`NoiseScale`] from `noise`, called only when it is
/// needed (automatic γv and at least one pit level), so that a caller holding one cloud
/// measures it once.
///
/// ```
/// use pitsil_core::{gamma::noise_aware_options_with, noise::NoiseScale, ReduceOptions};
/// let o = ReduceOptions::default();
/// assert_eq!(noise_aware_options_with(NoiseScale::default, &o, -1e-4), o);
/// let noisy = NoiseScale { ratio: 0.2, coarse_ratio: 0.06 };
/// assert_ne!(noise_aware_options_with(|| noisy, &o, -1.2e-5), o);
/// assert_eq!(noise_aware_options_with(|| unreachable!(), &ReduceOptions::paper(), -1e-5), ReduceOptions::paper());
/// ```
pub fn noise_aware_options_with(
    noise: impl FnOnce() -> NoiseScale,
    options: &ReduceOptions,
    gamma_v: f64,
) -> ReduceOptions {
    let mut out = options.clone();
    let Some(weakest_e) = options.pit_levels.iter().map(|l| l.e).reduce(f64::max) else {
        return out;
    };
    if options.gamma_v == GammaChoice::Auto {
        let weakest = AUTO_PIT_GAMMA * 0.01 / weakest_e;
        let noise = noise();
        // The density γ behind γv (the noise weakening undone).
        let density = gamma_v * noise_weakening(&noise);
        let scale = pit_noise_scale(noise.ratio, density, weakest);
        if scale < 1.0 {
            for l in &mut out.pit_levels {
                l.e /= scale;
            }
        }
    }
    out
}

/// One point in the cube-map frame: face, gnomonic coordinates and distance.
#[derive(Clone, Copy)]
struct Dir {
    face: u8,
    x: f64,
    y: f64,
    r: f64,
}

/// Orthonormal frame whose third axis is `axis` (a unit vector).
fn frame(axis: DVec3) -> [DVec3; 3] {
    let helper = if axis.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
    let e1 = axis.cross(helper).normalize();
    let e2 = axis.cross(e1);
    [e1, e2, axis]
}

/// Cube-map coordinates of the direction `v` (any length > 0) in `frame`.
fn cube_map(v: DVec3, f: &[DVec3; 3]) -> (u8, f64, f64) {
    let a = [v.dot(f[0]), v.dot(f[1]), v.dot(f[2])];
    // Dominant axis k and its sign pick the face; the other two give the gnomonic coordinates.
    let k = if a[2].abs() >= a[0].abs() && a[2].abs() >= a[1].abs() {
        2
    } else if a[0].abs() >= a[1].abs() {
        0
    } else {
        1
    };
    let (i, j) = [(1, 2), (2, 0), (0, 1)][k];
    let face = (2 * k + (a[k] < 0.0) as usize) as u8;
    (face, a[i] / a[k].abs(), a[j] / a[k].abs())
}

/// Cell key of a direction for cell size `h`.
#[inline]
fn cell_key(d: &Dir, h: f64) -> u64 {
    // |x|, |y| ≤ 1 and h ≥ 1e−7, so the cell indices fit in 28 bits after the offset.
    let i = ((d.x / h).floor() as i64 + (1 << 27)) as u64;
    let j = ((d.y / h).floor() as i64 + (1 << 27)) as u64;
    ((d.face as u64) << 56) | (i << 28) | j
}

/// How densely the front surface of a cloud samples the directions seen from a viewpoint: the
/// measurements [`auto_gamma`] is computed from (steps 1–3 of the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontSampling {
    /// Solid angle `Ω` covered by the directions to the points (steradians).
    pub solid_angle: f64,
    /// Points in the front layer of their direction cell, `n_f`.
    pub front_points: usize,
    /// Points used (finite and different from the viewpoint).
    pub points: usize,
    /// Log-depth range `D = ln(r_max / r_min)` of the distances from the viewpoint.
    pub depth_range: f64,
}

impl FrontSampling {
    /// The front angular spacing `δ = √(Ω / n_f)` (radians).
    ///
    /// ```
    /// use pitsil_core::gamma::FrontSampling;
    /// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: 0.3 };
    /// assert!((s.spacing() - 0.002).abs() < 1e-12);
    /// ```
    pub fn spacing(&self) -> f64 {
        (self.solid_angle / self.front_points.max(1) as f64).sqrt()
    }
}

/// The [`FrontSampling`] of `points` seen from `viewpoint`, or `None` when fewer than 4 points
/// are finite and different from the viewpoint (or the viewpoint is not finite).
///
/// ```
/// use pitsil_core::{gamma::front_sampling, DVec3};
/// // A 100 x 100 grid of spacing 0.01 seen face-on from 10 units: δ ≈ 0.001 rad.
/// let pts: Vec<DVec3> = (0..10_000)
///     .map(|i| DVec3::new((i % 100) as f64 * 0.01, (i / 100) as f64 * 0.01, 0.0))
///     .collect();
/// let s = front_sampling(&pts, DVec3::new(0.5, 0.5, 10.0)).unwrap();
/// assert!(s.front_points > 9_000, "{s:?}");
/// assert!((s.spacing() / 1e-3 - 1.0).abs() < 0.1, "{s:?}");
/// assert_eq!(front_sampling(&pts[..3], DVec3::ZERO), None);
/// ```
pub fn front_sampling(points: &[DVec3], viewpoint: DVec3) -> Option<FrontSampling> {
    if !viewpoint.is_finite() {
        return None;
    }
    // Relative vectors, their mean direction.
    let mut mean = DVec3::ZERO;
    let mut count = 0usize;
    for &p in points {
        let v = p - viewpoint;
        let r = v.length();
        if r > 0.0 && r.is_finite() {
            mean += v / r;
            count += 1;
        }
    }
    if count < 4 {
        return None;
    }
    let axis = if mean.length() > 1e-3 * count as f64 {
        mean.normalize()
    } else {
        DVec3::Z
    };
    let f = frame(axis);
    let dirs: Vec<Dir> = points
        .iter()
        .filter_map(|&p| {
            let v = p - viewpoint;
            let r = v.length();
            (r > 0.0 && r.is_finite()).then(|| {
                let (face, x, y) = cube_map(v, &f);
                Dir { face, x, y, r }
            })
        })
        .collect();
    let n = dirs.len() as f64;
    let (r_min, r_max) = dirs
        .iter()
        .fold((f64::INFINITY, 0f64), |(lo, hi), d| (lo.min(d.r), hi.max(d.r)));

    // Initial cell size from the cone the cloud fills (solid angle 2π(1 − cos θmax)), refined so
    // that occupied cells hold POINTS_PER_CELL points on average.
    let cos_max = points
        .iter()
        .filter_map(|&p| {
            let v = p - viewpoint;
            let r = v.length();
            (r > 0.0 && r.is_finite()).then(|| v.dot(axis) / r)
        })
        .fold(1.0f64, f64::min);
    let cone = (2.0 * std::f64::consts::PI * (1.0 - cos_max)).max(1e-12);
    let mut h = (cone * POINTS_PER_CELL / n).sqrt().clamp(1e-7, 0.5);
    let mut keys: Vec<u64> = Vec::with_capacity(dirs.len());
    for _ in 0..6 {
        keys.clear();
        keys.extend(dirs.iter().map(|d| cell_key(d, h)));
        keys.sort_unstable();
        let mut cells = 1usize;
        for w in keys.windows(2) {
            cells += (w[0] != w[1]) as usize;
        }
        let avg = n / cells as f64;
        let ratio = POINTS_PER_CELL / avg;
        if (ratio - 1.0).abs() < 0.1 {
            break;
        }
        h = (h * ratio.sqrt().clamp(0.25, 4.0)).clamp(1e-7, 0.5);
    }

    // Depth buffer per cell: sort by (cell, distance); the first point of a cell is its nearest.
    let mut order: Vec<(u64, f64, u32)> = dirs
        .iter()
        .enumerate()
        .map(|(i, d)| (cell_key(d, h), d.r, i as u32))
        .collect();
    order.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut solid_angle = 0.0;
    let mut front = 0usize;
    let mut start = 0;
    while start < order.len() {
        let key = order[start].0;
        let mut end = start + 1;
        while end < order.len() && order[end].0 == key {
            end += 1;
        }
        // Cell centre in gnomonic coordinates.
        let ci = ((key >> 28) & ((1 << 28) - 1)) as i64 - (1 << 27);
        let cj = (key & ((1 << 28) - 1)) as i64 - (1 << 27);
        let (cx, cy) = ((ci as f64 + 0.5) * h, (cj as f64 + 0.5) * h);
        let s = 1.0 + cx * cx + cy * cy;
        solid_angle += h * h / (s * s.sqrt());
        let h_theta = h / s.powf(0.75);
        let limit = order[start].1 * (1.0 + FRONT_SLOPE * h_theta);
        front += order[start..end].iter().take_while(|e| e.1 <= limit).count();
        start = end;
    }
    Some(FrontSampling {
        solid_angle,
        front_points: front,
        points: dirs.len(),
        depth_range: (r_max / r_min).ln(),
    })
}

/// The automatic γv for `points` seen from `viewpoint` (always in [[`GAMMA_MIN`], [`GAMMA_MAX`]]).
///
/// See the module documentation for the derivation. Points equal to the viewpoint and
/// non-finite points are ignored; with fewer than 4 usable points the result is
/// [`GAMMA_FALLBACK`].
///
/// ```
/// use pitsil_core::{gamma::{auto_gamma, density_gamma}, DVec3};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let eye = DVec3::new(5.0, 5.0, 5.0);
/// assert!(auto_gamma(&pts, eye) < 0.0);
/// // Too few points to measure any noise: the density formula's value.
/// assert_eq!(auto_gamma(&pts, eye), density_gamma(&pts, eye));
/// ```
pub fn auto_gamma(points: &[DVec3], viewpoint: DVec3) -> f64 {
    auto_gamma_with(points, viewpoint, &NoiseScale::of(points))
}

/// [`auto_gamma`] with the cloud's [`NoiseScale`] already measured (it does not depend on the
/// viewpoint).
///
/// ```
/// use pitsil_core::{gamma::{auto_gamma_with, density_gamma}, noise::NoiseScale, DVec3};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let eye = DVec3::new(5.0, 5.0, 5.0);
/// let noisy = NoiseScale { ratio: 0.2, coarse_ratio: 0.05 };
/// let g = auto_gamma_with(&pts, eye, &noisy);
/// assert!((g / density_gamma(&pts, eye) - 1.0 / 1.4).abs() < 1e-12);
/// ```
pub fn auto_gamma_with(points: &[DVec3], viewpoint: DVec3, noise: &NoiseScale) -> f64 {
    let g = density_gamma(points, viewpoint) / noise_weakening(noise);
    g.clamp(GAMMA_MIN, GAMMA_MAX)
}

/// γv from the front angular density alone, `−K·δ^{5/3}·D^{−1/2}` (the module documentation,
/// "The estimate"), without the noise weakening.
///
/// ```
/// use pitsil_core::{gamma::density_gamma, DVec3};
/// let pts = vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// assert!(density_gamma(&pts, DVec3::new(5.0, 5.0, 5.0)) < 0.0);
/// ```
pub fn density_gamma(points: &[DVec3], viewpoint: DVec3) -> f64 {
    match front_sampling(points, viewpoint) {
        Some(s) => gamma_of_sampling(&s),
        None => GAMMA_FALLBACK,
    }
}

/// The automatic γv of a [`FrontSampling`] (the formula of the module documentation).
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling};
/// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: 0.3 };
/// let g = gamma_of_sampling(&s);
/// assert!(g < -1e-5 && g > -1e-3, "{g}");
/// ```
pub fn gamma_of_sampling(s: &FrontSampling) -> f64 {
    let depth = s.depth_range.clamp(DEPTH_RANGE_MIN, DEPTH_RANGE_MAX);
    let g = -AUTO_K * s.spacing().powf(AUTO_EXPONENT) * depth.powf(-DEPTH_EXPONENT);
    if g.is_finite() {
        g.clamp(GAMMA_MIN, GAMMA_MAX)
    } else {
        GAMMA_FALLBACK
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_inputs() {
        assert_eq!(auto_gamma(&[], DVec3::ZERO), GAMMA_FALLBACK);
        assert_eq!(auto_gamma(&[DVec3::ZERO; 100], DVec3::ZERO), GAMMA_FALLBACK);
        assert_eq!(auto_gamma(&[DVec3::X, DVec3::Y], DVec3::ZERO), GAMMA_FALLBACK);
        let nan = [DVec3::NAN, DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
        assert!(auto_gamma(&nan, DVec3::ZERO).is_finite());
        assert_eq!(
            auto_gamma(&[DVec3::X; 4], DVec3::new(f64::NAN, 0.0, 0.0)),
            GAMMA_FALLBACK
        );
        // All points on one ray, or identical: still a clamped, finite value.
        let ray: Vec<DVec3> = (1..100).map(|i| DVec3::X * i as f64).collect();
        let g = auto_gamma(&ray, DVec3::ZERO);
        assert!((GAMMA_MIN..=GAMMA_MAX).contains(&g), "{g}");
        let g = auto_gamma(&[DVec3::ONE; 50], DVec3::ZERO);
        assert!((GAMMA_MIN..=GAMMA_MAX).contains(&g), "{g}");
    }

    #[test]
    fn surrounding_cloud_and_order_invariance() {
        // Points all around the viewpoint (a room scan): the cube map covers every face.
        let mut pts: Vec<DVec3> = (0..5000)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / 5000.0;
                let t = i as f64 * 2.399963;
                let r = (1.0 - z * z).sqrt();
                DVec3::new(r * t.cos(), r * t.sin(), z) * (3.0 + (i % 7) as f64 * 0.01)
            })
            .collect();
        let g = auto_gamma(&pts, DVec3::ZERO);
        // Ω = 4π over ~5000 front points: δ ≈ 0.05.
        // Depths 3–3.06: D is raised to DEPTH_RANGE_MIN.
        let expect = -AUTO_K
            * (4.0 * std::f64::consts::PI / 5000.0).sqrt().powf(AUTO_EXPONENT)
            * DEPTH_RANGE_MIN.powf(-DEPTH_EXPONENT);
        assert!((g / expect - 1.0).abs() < 0.3, "{g} vs {expect}");
        pts.reverse();
        assert_eq!(g, auto_gamma(&pts, DVec3::ZERO));
    }

    /// `n` seeded random points on a bumpy sphere (radius `1 + 0.08·sin 6θ·sin 6φ`), moved along
    /// the radius by Gaussian noise of `sigma`.
    fn bumpy_sphere(n: usize, sigma: f64) -> Vec<DVec3> {
        let mut r = crate::rng::SplitMix64(11);
        (0..n)
            .map(|_| {
                let z = 2.0 * r.next_f64() - 1.0;
                let t = std::f64::consts::TAU * r.next_f64();
                let phi = z.acos();
                let (u1, u2) = (r.next_f64(), r.next_f64());
                let g = (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                let rad = 1.0 + 0.08 * (6.0 * t).sin() * (6.0 * phi).sin() + sigma * g;
                let s = (1.0 - z * z).sqrt();
                DVec3::new(s * t.cos(), s * t.sin(), z) * rad
            })
            .collect()
    }

    fn kept(points: &[DVec3], c: DVec3) -> f64 {
        let r = crate::reduce(points, c, &ReduceOptions::default()).unwrap();
        r.selected_indices.len() as f64 / points.len() as f64
    }

    #[test]
    fn noisy_dense_cloud_keeps_what_its_sparse_subsample_keeps() {
        let c = DVec3::new(0.0, 0.0, 6.0);
        // Noise of 0.6% of the radius: ~0.36 of the dense spacing, ~0.09 of the sparse one.
        let dense = bumpy_sphere(64_000, 0.006);
        let sparse: Vec<DVec3> = crate::progressive::preview_indices(dense.len(), 16, 3)
            .iter()
            .map(|&i| dense[i as usize])
            .collect();
        let (kd, ks) = (kept(&dense, c), kept(&sparse, c));
        assert!((kd / ks - 1.0).abs() < 0.25, "dense {kd} sparse {ks}");
        for k in [kd, ks] {
            assert!((0.08..=0.30).contains(&k), "dense {kd} sparse {ks}");
        }
        // The noise is seen on the dense cloud only, and its pit exponents are capped.
        let noise = NoiseScale::of(&dense);
        assert!(noise.ratio > 0.1, "{noise:?}");
        let o = ReduceOptions::default();
        let capped = noise_aware_options(&dense, &o, auto_gamma(&dense, c));
        assert!(capped.pit_levels[0].e > 2.0 * o.pit_levels[0].e);
        // It is noise (its residual does not grow with the spacing), and γv is weakened by it.
        assert_eq!(noise.noise_part(), noise.ratio, "{noise:?}");
        let weakened = auto_gamma(&dense, c) / density_gamma(&dense, c);
        assert!((weakened - 1.0 / noise_weakening(&noise)).abs() < 1e-12);
        assert_eq!(weakened, 1.0 / NOISE_GAMMA_WEAKENING, "{noise:?}");
    }

    #[test]
    fn clean_clouds_keep_their_pit_exponents() {
        let c = DVec3::new(0.0, 0.0, 6.0);
        let o = ReduceOptions::default();
        for n in [4_000, 64_000] {
            let clean = bumpy_sphere(n, 0.0);
            let g = auto_gamma(&clean, c);
            assert_eq!(noise_aware_options(&clean, &o, g), o, "{n} points");
            // Its residual is shape: γv is the density formula's.
            assert_eq!(g, density_gamma(&clean, c), "{n} points");
        }
    }

    #[test]
    fn invariant_to_scale_and_translation() {
        let pts: Vec<DVec3> = (0..3000)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / 3000.0;
                let t = i as f64 * 2.399963;
                let r = (1.0 - z * z).sqrt();
                DVec3::new(r * t.cos(), r * t.sin(), z)
            })
            .collect();
        let c = DVec3::new(0.5, 1.0, 4.0);
        let g = auto_gamma(&pts, c);
        let moved: Vec<DVec3> = pts.iter().map(|&p| p * 8.0 + DVec3::splat(100.0)).collect();
        let g2 = auto_gamma(&moved, c * 8.0 + DVec3::splat(100.0));
        assert!((g / g2 - 1.0).abs() < 1e-3, "{g} {g2}");
    }
}
