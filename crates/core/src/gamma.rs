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
//! # Noise: γv and its field
//!
//! On noisy samples the best γ is weaker than the density formula above gives: noise dips are
//! dropped from `V` (recall falls) before the leaks behind thin parts are stopped. With the noise
//! part `ρ_n` of the noise ratio ([`crate::noise::NoiseScale::noise_part`]: the part of the
//! residual that does not grow with the spacing, 0 on clean meshes), the automatic γv is
//!
//! `γv = γ_density / w`, with `w` = 1 up to `ρ_n = 0.05`, rising linearly to 1.4 at
//! `ρ_n = 0.09`, 1.4 beyond ([`noise_weakening`], [`NOISE_GAMMA_RAMP`], [`NOISE_GAMMA_WEAKENING`]).
//!
//! The benchmark meshes sampled at 200k points with σ = 0.02% of the diagonal (`ρ_n` ≈ 0.1) and
//! at 1M points (`ρ_n` ≈ 0.2) get `w` = 1.4. Clean meshes keep the density value, and so does
//! the scanned nefertiti bust (`ρ_n` = 0.047, whose best γ is not weaker).
//!
//! The weakening is for the noise dips, but it also lets the far sides of thin parts leak
//! through their near sides. So the hull of `V` withdraws it in the directions where thin parts
//! are seen: it takes γv times a factor `m(θ)` that varies over the directions `θ` from the
//! viewpoint ([`GammaField`]),
//!
//! `m(θ) = w / (1 + (w − 1)·g(b(θ)))`, from 1 (all of the weakening) to `w` (none of it),
//!
//! with `g` falling from 1 to 0 as `b(θ)` rises from 0.15 to 0.25 ([`THIN_GATE`]). `b(θ)` is the
//! local near-behind fraction: the share of the points lying 2–10% of the diagonal behind the
//! surface in front of them ([`FrontSampling::near_behind`]; the far sides of arms, legs and
//! walls), counted on coarse cube-map cells ([`FIELD_CELLS_ACROSS`] = 16 across the view),
//! averaged over each cell and its eight neighbours and interpolated bilinearly. The hull reads
//! `m(θ)·(ln r − ln r_ref)` in place of `ln r` (`r_ref` the median distance), so where `m` is
//! constant it is the exponential inversion with exponent `γv·m`. [`crate::reduce()`] and
//! [`crate::reduce::auto_visible`] take `V` so; the pit and silhouette hulls keep γv.
//!
//! The factor must vary slowly. Measured on the clean maxplanck, rocker and nefertiti meshes
//! from the 78 extended viewpoints, giving each thin point (`benches/src/thickness.rs`) the γ
//! best on the thin points and the other points the γ best on all points (an oracle) puts only
//! 154 of 234 cases within 0.02 F1 of the best fixed γ; the same two values blended by the thin
//! fraction of the coarse cells, as the field blends, put 234 of 234 there and meet the thin
//! points' target in 176 of 176. Cells 8 or 32 across instead of 16 do worse.
//!
//! The gate and the cell size were chosen on the noisy extended benchmark (`visibility_accuracy
//! --extended --noise normal:0.0002 --points 200000`; the table is in `benches/ACCURACY.md`).
//! Against one γv per view that withdrew half of the weakening past a view-wide near-behind
//! fraction of 0.11–0.15, the field keeps the cases within 0.02 F1 of the best fixed γ at 773 of
//! 780 (worst −0.031 against −0.035) and raises those that meet the target on the thin points
//! alone from 658 to 710 of 777. Gates that start lower do more for the thin parts (0.10–0.20:
//! 724) but cost the busts, which want the weakening (768 of 780).
//!
//! `b` is measured behind the farthest of the nearest points of a cell and its eight
//! neighbours, so that a surface seen at a grazing angle does not count as behind itself. Over a
//! whole view it moves little with the density: each mesh's median over the 78 views moves by
//! at most 0.04 between its own vertices (10k–437k) and 1M samples. A factor on γv that keeps
//! growing with `ρ_n` (`1 + A·ρ_n`) does no better at 200k and goes too far at 1M (the
//! elephant's best γ is near the density value there). Without the floor on `ρ_n`, two more
//! clean nefertiti views miss.
//!
//! # Noise: previews
//!
//! A preview reduces a 1/`F` subsample as a cloud of its own ([`crate::progressive`]): γv
//! follows its density, and the pit levels keep their exponents, which is right for what they
//! are meant to read (concavities of radius below ~`|γp|·r`, resolved at either density). The
//! noise is another matter. The subsample's spacing is `√F` times larger, so at a fixed
//! exponent the depth `ε*` that drops a point grows `F` times, while the residual grows only
//! `√F·ρ_sub/ρ` times (`ρ`, `ρ_sub` the two clouds' noise ratios; 1 for white noise): the
//! subsample's levels read the noise `b = √F·ρ/ρ_sub` times less deeply than the full cloud's.
//! On a noisy cloud whose full reduction keeps noise pits, the preview then shows far fewer: a
//! TSDF fragment (`open3d_frag_115`, relief of 1–4 spacings) kept 0.05–0.28 of the full
//! reduction's fraction in its 1/16 preview. So a preview's pit exponents are multiplied by
//! `min(F, b)^w` ([`subsample_pit_boost`], `F` being what white noise needs, `w` the full cloud's
//! [`NoiseScale::noise_weight`](crate::noise::NoiseScale::noise_weight): clean clouds get no
//! boost), within the subsample's own noise cap ([`ReduceOptions::subsample_of`](crate::ReduceOptions::subsample_of)
//! carries the full cloud's noise and `F`). Range data from its sensor is left out: its pits
//! are mostly the bands beside depth edges, resolved at either density, and boosted previews of
//! the shared range frames read them 1.1–1.25 times as often.
//!
//! The boost also reads more of the resolved concavities (its exponents are stronger), so a
//! cloud whose residual counts as noise but whose pits are mostly shape gets a preview a little
//! darker than its full result: on the scanned Nefertiti bust (growth 2.2, like the fragment's
//! 2.7) the 1/16 preview keeps 1.2–1.3 times the full fraction, against 0.87–0.95 unboosted.
//! Figures for the shared files are in `BENCHMARKS.md` ("Previews of the shared files").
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

mod field;
mod front;
mod noise_aware;

pub use field::{GammaField, FIELD_CELLS_ACROSS, THIN_GATE};
pub use front::{front_sampling, FrontSampling, FRONT_SLOPE, NEAR_BEHIND, POINTS_PER_CELL};
pub use noise_aware::{
    noise_aware_options, noise_aware_options_with, noise_weakening, pit_noise_scale, subsample_pit_boost,
    NOISE_GAMMA_RAMP, NOISE_GAMMA_WEAKENING, NOISE_PIT_K, REFERENCE_K,
};

use crate::noise::NoiseScale;
use glam::DVec3;

/// The constant `K` of `γv = −K·δ^{5/3}·D^{−1/2}`.
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling, AUTO_EXPONENT, AUTO_K, DEPTH_EXPONENT};
/// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: 0.25, near_behind: 0.0 };
/// let expect = -AUTO_K * s.spacing().powf(AUTO_EXPONENT) * s.depth_range.powf(-DEPTH_EXPONENT);
/// assert!((gamma_of_sampling(&s) / expect - 1.0).abs() < 1e-12);
/// ```
pub const AUTO_K: f64 = 3.2;

/// The exponent of the angular spacing `δ` in `γv = −K·δ^{5/3}·D^{−1/2}`.
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling, AUTO_EXPONENT};
/// // Four times the front points halve the spacing: γv shrinks by 2^(5/3).
/// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: 0.25, near_behind: 0.0 };
/// let dense = FrontSampling { front_points: 40_000, ..s };
/// let ratio = gamma_of_sampling(&s) / gamma_of_sampling(&dense);
/// assert!((ratio - 2f64.powf(AUTO_EXPONENT)).abs() < 1e-9);
/// ```
pub const AUTO_EXPONENT: f64 = 5.0 / 3.0;

/// The exponent of the log-depth range `D` in `γv = −K·δ^{5/3}·D^{−1/2}`.
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling, DEPTH_EXPONENT};
/// // Four times the log-depth range: γv half as strong.
/// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: 0.1, near_behind: 0.0 };
/// let deep = FrontSampling { depth_range: 0.4, ..s };
/// let ratio = gamma_of_sampling(&s) / gamma_of_sampling(&deep);
/// assert!((ratio - 4f64.powf(DEPTH_EXPONENT)).abs() < 1e-9);
/// ```
pub const DEPTH_EXPONENT: f64 = 0.5;

/// Smallest log-depth range `D` used by the formula (smaller ranges are raised to it).
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling, DEPTH_RANGE_MIN};
/// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: DEPTH_RANGE_MIN, near_behind: 0.0 };
/// let flat = FrontSampling { depth_range: 0.001, ..s };
/// assert_eq!(gamma_of_sampling(&flat), gamma_of_sampling(&s));
/// ```
pub const DEPTH_RANGE_MIN: f64 = 0.05;

/// Largest log-depth range `D` used by the formula (larger ranges are lowered to it).
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling, DEPTH_RANGE_MAX};
/// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: DEPTH_RANGE_MAX, near_behind: 0.0 };
/// let deep = FrontSampling { depth_range: 3.0, ..s };
/// assert_eq!(gamma_of_sampling(&deep), gamma_of_sampling(&s));
/// ```
pub const DEPTH_RANGE_MAX: f64 = 1.0;

/// Most negative γv that [`auto_gamma`] returns.
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling, GAMMA_MIN};
/// // Ten points over a hemisphere: far too sparse for the formula, clamped.
/// let sparse = FrontSampling { solid_angle: 6.0, front_points: 10, points: 10, depth_range: 0.2, near_behind: 0.0 };
/// assert_eq!(gamma_of_sampling(&sparse), GAMMA_MIN);
/// ```
pub const GAMMA_MIN: f64 = -1e-1;

/// Least negative γv that [`auto_gamma`] returns.
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling, GAMMA_MAX};
/// let dense = FrontSampling { solid_angle: 1e-6, front_points: 100_000_000, points: 100_000_000, depth_range: 0.2, near_behind: 0.0 };
/// assert_eq!(gamma_of_sampling(&dense), GAMMA_MAX);
/// ```
pub const GAMMA_MAX: f64 = -1e-6;

/// γv returned when fewer than 4 points differ from the viewpoint (no hull can be built anyway).
///
/// ```
/// use pitsil_core::{gamma::{auto_gamma, GAMMA_FALLBACK}, DVec3};
/// assert_eq!(auto_gamma(&[DVec3::X, DVec3::Y], DVec3::ZERO), GAMMA_FALLBACK);
/// ```
pub const GAMMA_FALLBACK: f64 = -1e-4;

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
    match front::sample_front(points, viewpoint, false) {
        Some(s) => weakened(&s, noise),
        None => GAMMA_FALLBACK,
    }
}

/// [`auto_gamma_with`] and the [`GammaField`] that varies it over the directions (`None` on a
/// clean cloud), from one pass over the points. [`crate::reduce()`] takes its visible set with
/// both.
///
/// ```
/// use pitsil_core::{gamma::{auto_gamma_field, auto_gamma_with}, noise::NoiseScale, DVec3};
/// let pts: Vec<DVec3> = (0..4_000).map(|i| DVec3::new((i % 64) as f64, (i / 64) as f64, 0.0)).collect();
/// let eye = DVec3::new(32.0, 32.0, 100.0);
/// let noisy = NoiseScale { ratio: 0.2, coarse_ratio: 0.05 };
/// let (g, field) = auto_gamma_field(&pts, eye, &noisy);
/// assert_eq!(g, auto_gamma_with(&pts, eye, &noisy));
/// assert!(field.is_some());
/// assert_eq!(auto_gamma_field(&pts, eye, &NoiseScale::default()).1, None);
/// ```
pub fn auto_gamma_field(points: &[DVec3], viewpoint: DVec3, noise: &NoiseScale) -> (f64, Option<GammaField>) {
    let weakening = noise_weakening(noise);
    if weakening <= 1.0 {
        return (auto_gamma_with(points, viewpoint, noise), None);
    }
    match front::ViewCells::of(points, viewpoint) {
        Some(cells) => (
            weakened(&cells.sampling, noise),
            GammaField::of_cells(&cells, weakening),
        ),
        None => (GAMMA_FALLBACK, None),
    }
}

/// The density γ of `s` divided by the noise weakening, clamped.
fn weakened(s: &FrontSampling, noise: &NoiseScale) -> f64 {
    (gamma_of_sampling(s) / noise_weakening(noise)).clamp(GAMMA_MIN, GAMMA_MAX)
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
    match front::sample_front(points, viewpoint, false) {
        Some(s) => gamma_of_sampling(&s),
        None => GAMMA_FALLBACK,
    }
}

/// The automatic γv of a [`FrontSampling`] (the formula of the module documentation).
///
/// ```
/// use pitsil_core::gamma::{gamma_of_sampling, FrontSampling};
/// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: 0.3, near_behind: 0.0 };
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
