//! Noise-aware parameters: the pit exponents capped and γv weakened for a noisy cloud, from its
//! [`NoiseScale`] (derived in [`crate::gamma`]'s documentation,
//! "Noise: the pit exponents" and "Noise: γv and its field").

use super::AUTO_EXPONENT;
use crate::noise::NoiseScale;
use crate::progressive::SubsampleOf;
use crate::reduce::{ReduceOptions, AUTO_PIT_GAMMA};
use glam::DVec3;

/// `K·D^{−1/2}` at the benchmark's standard views (`D ≈ 0.2`): the constant that turns an
/// automatic γv back into the front spacing it stands for, `δ = (|γv| / 7)^{3/5}`, in the noise
/// cap of the pit exponents.
///
/// ```
/// use pitsil_core::gamma::{AUTO_K, REFERENCE_K};
/// // K·D^(−1/2) at D = 0.2.
/// assert!((AUTO_K / 0.2f64.sqrt() - REFERENCE_K).abs() < 0.2);
/// ```
pub const REFERENCE_K: f64 = 7.0;

/// The noise parts `ρ_n` between which the noise weakening of the automatic γv ramps up
/// (none below the first, [`NOISE_GAMMA_WEAKENING`] above the second).
///
/// ```
/// use pitsil_core::{gamma::{noise_weakening, NOISE_GAMMA_RAMP}, noise::NoiseScale};
/// // A residual that does not grow (coarse ratio a quarter of the fine one) is all noise.
/// let at = |rho: f64| noise_weakening(&NoiseScale { ratio: rho, coarse_ratio: rho / 4.0 });
/// assert_eq!(at(NOISE_GAMMA_RAMP.0), 1.0);
/// assert!(at(0.5 * (NOISE_GAMMA_RAMP.0 + NOISE_GAMMA_RAMP.1)) > 1.0);
/// ```
pub const NOISE_GAMMA_RAMP: (f64, f64) = (0.05, 0.09);

/// The largest divisor of the automatic γv for noise ([`crate::gamma`], "Noise: γv and its field").
///
/// ```
/// use pitsil_core::{gamma::{noise_weakening, NOISE_GAMMA_WEAKENING}, noise::NoiseScale};
/// assert_eq!(noise_weakening(&NoiseScale { ratio: 0.5, coarse_ratio: 0.125 }), NOISE_GAMMA_WEAKENING);
/// ```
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
///
/// ```
/// use pitsil_core::gamma::{pit_noise_scale, NOISE_PIT_K, REFERENCE_K};
/// // At the cap the weakest level's exponent is K·δ/ρ.
/// let (rho, density, weakest): (f64, f64, f64) = (0.2, -7e-5, -3e-3);
/// let delta = (density.abs() / REFERENCE_K).powf(0.6);
/// let scale = pit_noise_scale(rho, density, weakest);
/// assert!((scale * weakest.abs() - NOISE_PIT_K * delta / rho).abs() < 1e-12);
/// ```
pub const NOISE_PIT_K: f64 = 0.1;

/// Factor on the automatic pit exponents (weakest level `weakest_pit`, < 0) for a cloud of
/// noise-to-spacing ratio `rho` whose density γ ([`density_gamma`](super::density_gamma)) is
/// `density`: `min(1, K·δ / (ρ·|γp|))` with `δ = (|density|/`[`REFERENCE_K`]`)^(3/5)` the front
/// angular spacing and `K =` [`NOISE_PIT_K`] ([`crate::gamma`], "Noise: the pit exponents").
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
    pit_scale_below(rho, density, weakest_pit, 1.0)
}

/// `min(ceiling, K·δ / (ρ·|γp|))`: [`pit_noise_scale`] with the ceiling `ceiling` instead of 1.
fn pit_scale_below(rho: f64, density: f64, weakest_pit: f64, ceiling: f64) -> f64 {
    let delta = (density.abs() / REFERENCE_K).powf(1.0 / AUTO_EXPONENT);
    let cap = NOISE_PIT_K * delta / rho / weakest_pit.abs();
    if cap.is_finite() {
        cap.min(ceiling)
    } else {
        ceiling
    }
}

/// The factor on the pit exponents of a subsample whose own noise ratio is `sub_ratio`, drawn
/// from the cloud `of`, that makes its levels read the cloud's noise as the full cloud's
/// levels read it ([`crate::gamma`], "Noise: previews"): `min(F, max(1, √F·ρ/ρ_sub))^w`, `F`
/// the factor, `ρ` the full cloud's ratio and `w` its [`NoiseScale::noise_weight`] (1 for
/// noise, 0 for the shape of a clean surface, which a subsample reads alike without it). `F`
/// bounds it: white noise, whose residual does not grow with the spacing at all, needs `F`.
///
/// ```
/// use pitsil_core::{gamma::subsample_pit_boost, noise::NoiseScale, progressive::SubsampleOf};
/// // Noise whose residual hardly grows with the spacing (growth 2.7): at four times the
/// // spacing the depth threshold of an exponent is 16 times deeper, the residual 2.7 times.
/// let noisy = SubsampleOf { noise: NoiseScale { ratio: 0.0217, coarse_ratio: 0.0147 }, factor: 16.0 };
/// let b = subsample_pit_boost(&noisy, 0.0147);
/// assert!((b - 16.0 / 2.71).abs() < 0.05, "{b}");
/// // A clean surface (growth 12): no boost.
/// let clean = SubsampleOf { noise: NoiseScale { ratio: 0.01, coarse_ratio: 0.03 }, factor: 16.0 };
/// assert_eq!(subsample_pit_boost(&clean, 0.03), 1.0);
/// // A subsample that seems to have almost no residual: at most F; none when unmeasured.
/// assert_eq!(subsample_pit_boost(&noisy, 1e-300), 16.0);
/// assert_eq!(subsample_pit_boost(&noisy, 0.0), 1.0);
/// ```
pub fn subsample_pit_boost(of: &SubsampleOf, sub_ratio: f64) -> f64 {
    // A subsample too small to measure (ratio 0) gets none.
    if sub_ratio.is_nan() || sub_ratio <= 0.0 {
        return 1.0;
    }
    // At most F: white noise (a residual that does not grow at all) needs exactly that.
    let b = (of.factor.sqrt() * of.noise.ratio / sub_ratio).min(of.factor);
    if b.is_finite() && b > 1.0 {
        b.powf(of.noise.noise_weight())
    } else {
        1.0
    }
}

/// `options` with noise-aware pit levels when γv is automatic (`gamma_v` the value
/// [`auto_gamma`](super::auto_gamma) gave): every pit exponent is multiplied by
/// [`pit_noise_scale`] (the divisors are divided by it), with `ρ` and the density γ from
/// [`NoiseScale::of`]`(points)`. A fixed γv (the paper's literal cascade) is left alone, and so
/// are clean clouds.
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
/// For a preview subsample (`options.subsample_of` set, `noise` the subsample's own) the
/// factor may also exceed 1, up to [`subsample_pit_boost`]: the pit exponents grow so that
/// the levels read the cloud's noise as the full cloud's levels read it (still capped by the
/// subsample's own noise). A clean cloud's subsample gets no boost, nor does range data.
///
/// ```
/// use pitsil_core::{gamma::noise_aware_options_with, noise::NoiseScale, progressive::SubsampleOf, ReduceOptions};
/// let o = ReduceOptions::default();
/// assert_eq!(noise_aware_options_with(NoiseScale::default, &o, -1e-4), o);
/// let noisy = NoiseScale { ratio: 0.2, coarse_ratio: 0.06 };
/// assert_ne!(noise_aware_options_with(|| noisy, &o, -1.2e-5), o);
/// assert_eq!(noise_aware_options_with(|| unreachable!(), &ReduceOptions::paper(), -1e-5), ReduceOptions::paper());
/// // A preview subsample of a TSDF fragment (noise that hardly grows with the spacing).
/// let sub = NoiseScale { ratio: 0.0147, coarse_ratio: 0.0 };
/// let of = SubsampleOf { noise: NoiseScale { ratio: 0.0217, coarse_ratio: 0.0147 }, factor: 16.0 };
/// let preview = noise_aware_options_with(|| sub, &o.clone().with_subsample_of(Some(of)), -1.4e-3);
/// assert!(preview.pit_levels[0].e < o.pit_levels[0].e / 4.0);
/// ```
pub fn noise_aware_options_with(
    noise: impl FnOnce() -> NoiseScale,
    options: &ReduceOptions,
    gamma_v: f64,
) -> ReduceOptions {
    let mut out = options.clone();
    let weakest_e = options.pit_levels.iter().map(|l| l.e).reduce(f64::max);
    if let (true, Some(weakest_e)) = (options.reads_noise(), weakest_e) {
        let weakest = AUTO_PIT_GAMMA * 0.01 / weakest_e;
        let noise = noise();
        // The density γ behind γv (the noise weakening undone).
        let density = gamma_v * noise_weakening(&noise);
        // Range data seen from its sensor is left out: its pits are mostly the bands beside depth
        // edges, which a subsample resolves (boosted, it reads them 1.1-1.25 times as often).
        let ceiling = match options.subsample_of {
            Some(of) if !options.range => subsample_pit_boost(&of, noise.ratio),
            _ => 1.0,
        };
        let scale = pit_scale_below(noise.ratio, density, weakest, ceiling);
        if scale != 1.0 {
            for l in &mut out.pit_levels {
                l.e /= scale;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gamma::{auto_gamma, density_gamma};
    use crate::noise::NoiseScale;
    use glam::DVec3;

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
}
