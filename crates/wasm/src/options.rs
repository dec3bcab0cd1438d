//! [`Options`]: the reduction's options as JS sees them (setters and getters over the core's
//! `ReduceOptions`).

use pitsil_core::{GammaChoice, Level, ReduceOptions};
use wasm_bindgen::prelude::*;

/// Options of a reduction (the CLI's `--gamma-v`, `--pit-e`, `--tones`, `--sil-e`,
/// `--sil-tones`, `--seed`, `--range`, and for a preview subsample the cloud it was drawn
/// from); the core's defaults until set.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Options {
    inner: ReduceOptions,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            inner: ReduceOptions::default().with_parallel(false),
        }
    }
}

impl Options {
    /// The core's options.
    pub fn core(&self) -> &ReduceOptions {
        &self.inner
    }

    /// Replaces the pit levels; `e` and `tones` must have the same length.
    pub fn try_set_pit_levels(&mut self, e: &[f64], tones: &[f64]) -> Result<(), String> {
        self.inner.pit_levels = levels("pit", e, tones)?;
        Ok(())
    }

    /// Replaces the silhouette levels; `s` and `tones` must have the same length.
    pub fn try_set_sil_levels(&mut self, s: &[f64], tones: &[f64]) -> Result<(), String> {
        self.inner.sil_levels = levels("silhouette", s, tones)?;
        Ok(())
    }
}

fn levels(kind: &str, e: &[f64], tones: &[f64]) -> Result<Vec<Level>, String> {
    if e.len() != tones.len() {
        return Err(format!(
            "{} {kind} divisors but {} tones: give one tone per level",
            e.len(),
            tones.len()
        ));
    }
    Ok(e.iter().zip(tones).map(|(&e, &t)| Level::new(e, t)).collect())
}

#[wasm_bindgen]
impl Options {
    /// The core's default options (automatic γv, the paper's pit cascade, the default
    /// silhouettes, seed 0, not range data).
    #[wasm_bindgen(constructor)]
    pub fn new() -> Options {
        Options::default()
    }

    /// Sets γv: a number (< 0), or `undefined` for the automatic choice.
    #[wasm_bindgen(js_name = setGammaV)]
    pub fn set_gamma_v(&mut self, gamma_v: Option<f64>) {
        self.inner.gamma_v = match gamma_v {
            Some(g) => GammaChoice::Fixed(g),
            None => GammaChoice::Auto,
        };
    }

    /// Sets the pit levels: divisors `e` and their tones (same length).
    #[wasm_bindgen(js_name = setPitLevels)]
    pub fn set_pit_levels(&mut self, e: &[f64], tones: &[f64]) -> Result<(), JsError> {
        self.try_set_pit_levels(e, tones).map_err(|m| JsError::new(&m))
    }

    /// Sets the silhouette levels: divisors `s` and their tones (same length).
    #[wasm_bindgen(js_name = setSilLevels)]
    pub fn set_sil_levels(&mut self, s: &[f64], tones: &[f64]) -> Result<(), JsError> {
        self.try_set_sil_levels(s, tones).map_err(|m| JsError::new(&m))
    }

    /// Sets the seed of the per-point draws (a `BigInt` in JS).
    #[wasm_bindgen(js_name = setSeed)]
    pub fn set_seed(&mut self, seed: u64) {
        self.inner.seed = seed;
    }

    /// Sets range-data mode (`V` = every point).
    #[wasm_bindgen(js_name = setRange)]
    pub fn set_range(&mut self, range: bool) {
        self.inner.range = range;
    }

    /// The points reduced are a preview subsample of a cloud whose noise is `[ratio,
    /// coarse_ratio]` ([`crate::Cloud::noise_scale`] of that cloud), `factor` times as many
    /// points (`pitsil_core::ReduceOptions::subsample_of`); [`Options::validate`] checks it.
    #[wasm_bindgen(js_name = setSubsampleOf)]
    pub fn set_subsample_of(&mut self, ratio: f64, coarse_ratio: f64, factor: f64) {
        self.inner.subsample_of = Some(pitsil_core::progressive::SubsampleOf {
            noise: pitsil_core::noise::NoiseScale { ratio, coarse_ratio },
            factor,
        });
    }

    /// γv: the number set, or `undefined` for the automatic choice.
    #[wasm_bindgen(getter, js_name = gammaV)]
    pub fn gamma_v(&self) -> Option<f64> {
        match self.inner.gamma_v {
            GammaChoice::Fixed(g) => Some(g),
            GammaChoice::Auto => None,
        }
    }

    /// The pit levels' divisors `e` (the core's defaults until set).
    #[wasm_bindgen(getter, js_name = pitE)]
    pub fn pit_e(&self) -> Vec<f64> {
        self.inner.pit_levels.iter().map(|l| l.e).collect()
    }

    /// The pit levels' tones.
    #[wasm_bindgen(getter, js_name = pitTones)]
    pub fn pit_tones(&self) -> Vec<f64> {
        self.inner.pit_levels.iter().map(|l| l.tone).collect()
    }

    /// The silhouette levels' divisors `s`.
    #[wasm_bindgen(getter, js_name = silE)]
    pub fn sil_e(&self) -> Vec<f64> {
        self.inner.sil_levels.iter().map(|l| l.e).collect()
    }

    /// The silhouette levels' tones.
    #[wasm_bindgen(getter, js_name = silTones)]
    pub fn sil_tones(&self) -> Vec<f64> {
        self.inner.sil_levels.iter().map(|l| l.tone).collect()
    }

    /// Throws the core's message when an option is out of range.
    pub fn validate(&self) -> Result<(), JsError> {
        self.inner.validate().map_err(|e| JsError::new(&e.to_string()))
    }

    /// A readable summary of the options (for logs).
    #[wasm_bindgen(js_name = toString)]
    pub fn to_js_string(&self) -> String {
        format!("{:?}", self.inner)
    }
}
