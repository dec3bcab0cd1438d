//! WebAssembly bindings of `pitsil-core`: the npm package `pitsil` and the browser demo (`web-demo/`).
//!
//! A thin wasm-bindgen layer: it converts typed arrays to and from the core's types and turns the
//! core's errors into JS exceptions carrying the core's message. It has no logic of its own.
//!
//! * [`Options`]: the reduction's options (γv, pit and silhouette levels, seed, range mode).
//! * [`Cloud`]: the points (from a `Float64Array` or `Float32Array`, xyz interleaved) with reusable
//!   hull buffers; runs the whole reduction, HPR, or the per-level pieces.
//! * [`job_count`], [`job_name`], [`Cloud::prepare_view`], [`Cloud::visible_set`],
//!   [`Cloud::job_set`] and [`Cloud::combine`]: the pieces that let the cascade's hulls run in
//!   separate Web Workers (the rays of a view computed once per worker, [`view`]). `combine` of
//!   the jobs' sets gives exactly what [`Cloud::reduce`] gives.
//! * [`Cloud::visible`] (HPR, as `pitsil visible`) and [`Cloud::hull_vertices`] (the exact
//!   convex hull's vertices).
//! * [`read_cloud`]: the CLI's readers (`pitsil-io` without LAS/E57), so that a page sees
//!   exactly the coordinates that `pitsil reduce` sees, and the CLI's dropping of non-finite
//!   records ([`LoadedCloud::finite_positions`], [`LoadedCloud::file_indices`]).
//!
//! The npm package `pitsil` (`crates/wasm/js/`, built by `crates/wasm/build-npm.sh`) wraps these
//! bindings in plain functions and a worker pool.
//!
//! All point indices are 0-based positions in the array given to the [`Cloud`]. The core needs
//! finite coordinates: the demo drops non-finite points first and maps indices back to the file.
//!
//! Label arrays of a [`Reduction`] hold one byte per point; the packed [`Reduction::labels`]
//! encoding is bit 0 = visible (in `V`), bit 1 = in some pit level, bit 2 = in some silhouette
//! level, bit 3 = selected.

use pitsil_core::noise::NoiseScale;
use pitsil_core::operators::OperatorContext;
use pitsil_core::reduce::{self as core_reduce, CascadeJob};
use pitsil_core::{DVec3, GammaChoice, Inversion, Level, ReduceOptions};
use std::path::Path;
use view::ViewRays;
use wasm_bindgen::prelude::*;

pub mod view;

/// Bit of [`Reduction::labels`]: the point is visible (in `V`).
pub const LABEL_VISIBLE: u8 = 1;
/// Bit of [`Reduction::labels`]: the point is in some pit level.
pub const LABEL_PIT: u8 = 2;
/// Bit of [`Reduction::labels`]: the point is in some silhouette level.
pub const LABEL_SIL: u8 = 4;
/// Bit of [`Reduction::labels`]: the point is selected.
pub const LABEL_SELECTED: u8 = 8;

/// Options of a reduction (the CLI's `--gamma-v`, `--pit-e`, `--tones`, `--sil-e`,
/// `--sil-tones`, `--seed`, `--range`); the core's defaults until set.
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

/// The result of a reduction: per-point labels (one byte per point) and the selection.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Reduction {
    inner: pitsil_core::Reduction,
}

impl Reduction {
    /// The core's result.
    pub fn core(&self) -> &pitsil_core::Reduction {
        &self.inner
    }
}

fn to_u32(v: &[usize]) -> Vec<u32> {
    v.iter().map(|&c| c as u32).collect()
}

#[wasm_bindgen]
impl Reduction {
    /// γv actually used.
    #[wasm_bindgen(getter, js_name = gammaV)]
    pub fn gamma_v(&self) -> f64 {
        self.inner.gamma_v
    }
    /// 1 where the point is in `V`, else 0.
    #[wasm_bindgen(getter)]
    pub fn visible(&self) -> Vec<u8> {
        self.inner.visible.iter().map(|&b| b as u8).collect()
    }
    /// Smallest pit level (1-based) holding the point, 0 if none.
    #[wasm_bindgen(getter, js_name = pitLevel)]
    pub fn pit_level(&self) -> Vec<u8> {
        self.inner.pit_level.clone()
    }
    /// Smallest silhouette level (1-based) holding the point, 0 if none.
    #[wasm_bindgen(getter, js_name = silLevel)]
    pub fn sil_level(&self) -> Vec<u8> {
        self.inner.sil_level.clone()
    }
    /// 1 where the point is selected, else 0.
    #[wasm_bindgen(getter)]
    pub fn selected(&self) -> Vec<u8> {
        self.inner.selected.iter().map(|&b| b as u8).collect()
    }
    /// Packed labels, one byte per point: bit 0 visible, bit 1 pit, bit 2 silhouette,
    /// bit 3 selected.
    #[wasm_bindgen(getter)]
    pub fn labels(&self) -> Vec<u8> {
        let r = &self.inner;
        (0..r.visible.len())
            .map(|i| {
                (if r.visible[i] { LABEL_VISIBLE } else { 0 })
                    | (if r.pit_level[i] > 0 { LABEL_PIT } else { 0 })
                    | (if r.sil_level[i] > 0 { LABEL_SIL } else { 0 })
                    | (if r.selected[i] { LABEL_SELECTED } else { 0 })
            })
            .collect()
    }
    /// Indices of the selected points, ascending.
    #[wasm_bindgen(getter, js_name = selectedIndices)]
    pub fn selected_indices(&self) -> Vec<u32> {
        self.inner.selected_indices.clone()
    }
    /// Number of points in `V`.
    #[wasm_bindgen(getter, js_name = visibleCount)]
    pub fn visible_count(&self) -> u32 {
        self.inner.visible_count() as u32
    }
    /// Number of selected points.
    #[wasm_bindgen(getter, js_name = selectedCount)]
    pub fn selected_count(&self) -> u32 {
        self.inner.selected_indices.len() as u32
    }
    /// Size of each pit level's set (before tones).
    #[wasm_bindgen(getter, js_name = pitCounts)]
    pub fn pit_counts(&self) -> Vec<u32> {
        to_u32(&self.inner.pit_counts)
    }
    /// Size of each silhouette level's set (before tones).
    #[wasm_bindgen(getter, js_name = silCounts)]
    pub fn sil_counts(&self) -> Vec<u32> {
        to_u32(&self.inner.sil_counts)
    }
    /// Kept points per pit level.
    #[wasm_bindgen(getter, js_name = pitKept)]
    pub fn pit_kept(&self) -> Vec<u32> {
        to_u32(&self.inner.pit_kept)
    }
    /// Kept points per silhouette level.
    #[wasm_bindgen(getter, js_name = silKept)]
    pub fn sil_kept(&self) -> Vec<u32> {
        to_u32(&self.inner.sil_kept)
    }
}

/// Points (xyz interleaved) with reusable hull buffers, the rays of the last view and the
/// cloud's noise once measured.
#[wasm_bindgen]
pub struct Cloud {
    points: Vec<DVec3>,
    ctx: OperatorContext,
    view: ViewRays,
    noise: Option<NoiseScale>,
    /// The first point with a non-finite coordinate, if any (no hull can take the cloud).
    non_finite: Option<usize>,
}

/// The noise of `points` at two scales, from `cached` once measured.
fn noise_of(points: &[DVec3], cached: &mut Option<NoiseScale>) -> NoiseScale {
    *cached.get_or_insert_with(|| NoiseScale::of(points))
}

fn chunks<T: Copy + Into<f64>>(positions: &[T]) -> Result<Vec<DVec3>, String> {
    if !positions.len().is_multiple_of(3) {
        return Err(format!(
            "positions must be xyz interleaved: length {} is not a multiple of 3",
            positions.len()
        ));
    }
    Ok(positions
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0].into(), c[1].into(), c[2].into()))
        .collect())
}

fn job_at(options: &Options, job: u32) -> Result<CascadeJob, String> {
    let jobs = core_reduce::cascade_jobs(&options.inner);
    jobs.get(job as usize)
        .copied()
        .ok_or_else(|| format!("job {job} does not exist: these options have {} jobs", jobs.len()))
}

/// The sets concatenated in `set_data`, `set_lengths[k]` indices for set `k`.
fn split_sets(set_data: &[u32], set_lengths: &[u32]) -> Result<Vec<Vec<u32>>, String> {
    let total: usize = set_lengths.iter().map(|&l| l as usize).sum();
    if total != set_data.len() {
        return Err(format!(
            "the set lengths add up to {total}, but {} indices were given",
            set_data.len()
        ));
    }
    let mut at = 0;
    Ok(set_lengths
        .iter()
        .map(|&l| {
            at += l as usize;
            set_data[at - l as usize..at].to_vec()
        })
        .collect())
}

/// The mask of `V` given as ascending indices of a cloud of `n` points.
fn mask_from_indices(visible: &[u32], n: usize) -> Result<Vec<bool>, String> {
    let mut mask = vec![false; n];
    for &i in visible {
        *mask
            .get_mut(i as usize)
            .ok_or_else(|| format!("the visible set holds index {i}, but the cloud has {n} points"))? = true;
    }
    Ok(mask)
}

impl Cloud {
    /// A cloud of these points.
    pub fn from_points(points: Vec<DVec3>) -> Cloud {
        Cloud {
            non_finite: points.iter().position(|p| !p.is_finite()),
            points,
            ctx: OperatorContext::new(),
            view: ViewRays::default(),
            noise: None,
        }
    }

    /// The points.
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    /// The cloud's noise at two scales ([`NoiseScale::of`]), measured at the first call.
    ///
    /// ```
    /// use pitsil_core::{noise::NoiseScale, DVec3};
    /// let pts: Vec<DVec3> = (0..1000).map(|i| DVec3::new((i % 40) as f64, (i / 40) as f64, 0.0)).collect();
    /// let mut c = pitsil_wasm::Cloud::from_points(pts.clone());
    /// assert_eq!(c.noise(), NoiseScale::of(&pts));
    /// ```
    pub fn noise(&mut self) -> NoiseScale {
        noise_of(&self.points, &mut self.noise)
    }

    /// Sets the cloud's noise from `[ratio, coarse_ratio]` ([`Cloud::noise_scale`] of another
    /// cloud of the same points); errors unless that is two finite numbers, neither negative.
    ///
    /// ```
    /// use pitsil_core::{noise::NoiseScale, DVec3};
    /// let mut c = pitsil_wasm::Cloud::from_points(vec![DVec3::X; 10]);
    /// c.set_noise(&[0.2, 0.05]).unwrap();
    /// assert_eq!(c.noise(), NoiseScale { ratio: 0.2, coarse_ratio: 0.05 });
    /// assert!(c.set_noise(&[0.2]).is_err());
    /// assert!(c.set_noise(&[f64::NAN, 0.0]).is_err());
    /// ```
    pub fn set_noise(&mut self, scale: &[f64]) -> Result<(), String> {
        match *scale {
            [ratio, coarse_ratio] if [ratio, coarse_ratio].iter().all(|x| x.is_finite() && *x >= 0.0) => {
                self.noise = Some(NoiseScale { ratio, coarse_ratio });
                Ok(())
            }
            _ => Err(format!(
                "a noise scale is [ratio, coarse ratio], two finite numbers not below 0, not {scale:?}"
            )),
        }
    }

    /// [`Cloud::prepare_view`] with Rust errors.
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// let mut c = pitsil_wasm::Cloud::from_points(vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE]);
    /// assert!(c.try_prepare_view(DVec3::splat(3.0)).is_ok());
    /// assert!(c.try_prepare_view(DVec3::new(f64::NAN, 0.0, 0.0)).is_err());
    /// ```
    pub fn try_prepare_view(&mut self, viewpoint: DVec3) -> Result<(), String> {
        if !viewpoint.is_finite() {
            return Err(pitsil_core::OperatorError::NonFiniteViewpoint.to_string());
        }
        if let Some(index) = self.non_finite {
            return Err(pitsil_core::HullError::NonFinite { index }.to_string());
        }
        self.view.fill(&self.points, viewpoint);
        Ok(())
    }

    /// [`Cloud::visible_set`] with Rust errors.
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// use pitsil_wasm::{Cloud, Options};
    /// // Two points on one ray from the viewpoint (the origin): only the nearer one is visible.
    /// let pts = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.5, 1.0, 0.0], [1.5, -1.0, 0.3], [1.5, 0.0, 1.0]];
    /// let mut c = Cloud::from_points(pts.iter().map(|&p| DVec3::from(p)).collect());
    /// let v = c.try_visible_set(DVec3::ZERO, -0.1, &Options::new()).unwrap();
    /// assert!(v.contains(&0) && !v.contains(&1));
    /// ```
    pub fn try_visible_set(
        &mut self,
        viewpoint: DVec3,
        gamma_v: f64,
        options: &Options,
    ) -> Result<Vec<u32>, String> {
        options.inner.validate().map_err(|e| e.to_string())?;
        self.try_prepare_view(viewpoint)?;
        self.view
            .visible_set(&mut self.ctx, gamma_v, &options.inner)
            .map_err(|e| e.to_string())
    }

    /// [`Cloud::job_set`] with Rust errors.
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// use pitsil_wasm::{Cloud, Options};
    /// let mut c = Cloud::from_points(vec![DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE]);
    /// let e = c.try_job_set(DVec3::splat(3.0), -1e-3, &[], &Options::new(), 9).unwrap_err();
    /// assert!(e.contains("job 9 does not exist"), "{e}");
    /// ```
    pub fn try_job_set(
        &mut self,
        viewpoint: DVec3,
        gamma_v: f64,
        visible: &[u32],
        options: &Options,
        job: u32,
    ) -> Result<Vec<u32>, String> {
        options.inner.validate().map_err(|e| e.to_string())?;
        let job = job_at(options, job)?;
        if let Some(&i) = visible.iter().find(|&&i| i as usize >= self.points.len()) {
            return Err(format!(
                "the visible set holds index {i}, but the cloud has {} points",
                self.points.len()
            ));
        }
        self.try_prepare_view(viewpoint)?;
        // The pit exponents as `reduce` uses them: capped for a noisy cloud with the automatic γv.
        let (points, cached) = (&self.points, &mut self.noise);
        let noise = || noise_of(points, cached);
        let aware = pitsil_core::gamma::noise_aware_options_with(noise, &options.inner, gamma_v);
        self.view
            .job_set(&mut self.ctx, gamma_v, visible, &aware, job)
            .map_err(|e| e.to_string())
    }

    /// [`Cloud::combine`] with Rust errors.
    ///
    /// The whole split pipeline, as the pool's workers run it:
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// use pitsil_wasm::{job_count, Cloud, Options};
    /// let pts: Vec<DVec3> = (0..2000)
    ///     .map(|i| {
    ///         let t = i as f64 * 2.399963;
    ///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
    ///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
    ///         DVec3::new(r * t.cos(), r * t.sin(), z)
    ///     })
    ///     .collect();
    /// let (vp, o) = (DVec3::new(0.0, 0.3, 4.0), Options::new());
    /// let mut c = Cloud::from_points(pts);
    /// let g = pitsil_core::reduce::resolve_gamma(c.points(), vp, o.core());
    /// let v = c.try_visible_set(vp, g, &o).unwrap();
    /// let sets: Vec<Vec<u32>> = (0..job_count(&o)).map(|k| c.try_job_set(vp, g, &v, &o, k).unwrap()).collect();
    /// let r = c.try_combine(&o, g, &v, &sets).unwrap();
    /// assert_eq!(r.core(), c.try_reduce(vp, &o).unwrap().core());
    /// ```
    pub fn try_combine(
        &self,
        options: &Options,
        gamma_v: f64,
        visible: &[u32],
        sets: &[Vec<u32>],
    ) -> Result<Reduction, String> {
        let jobs = core_reduce::cascade_jobs(&options.inner).len();
        if sets.len() != jobs {
            return Err(format!(
                "{} job sets given, but these options have {jobs} jobs",
                sets.len()
            ));
        }
        let mask = mask_from_indices(visible, self.points.len())?;
        Ok(Reduction {
            inner: core_reduce::combine(&options.inner, gamma_v, mask, sets),
        })
    }

    /// [`Cloud::visible`] with Rust errors; giving both `gamma` and `radius` is an error.
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// use pitsil_wasm::Cloud;
    /// // Two points on one ray from the viewpoint (the origin): only the nearer one is visible.
    /// let pts = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.5, 1.0, 0.0], [1.5, -1.0, 0.3], [1.5, 0.0, 1.0]];
    /// let mut c = Cloud::from_points(pts.iter().map(|&p| DVec3::from(p)).collect());
    /// let v = c.try_visible(DVec3::ZERO, Some(-0.1), None).unwrap();
    /// assert!(v.contains(&0) && !v.contains(&1));
    /// assert!(c.try_visible(DVec3::splat(3.0), Some(-0.1), Some(1.0)).is_err());
    /// ```
    pub fn try_visible(
        &mut self,
        viewpoint: DVec3,
        gamma: Option<f64>,
        radius: Option<f64>,
    ) -> Result<Vec<u32>, String> {
        let inversion = match (gamma, radius) {
            (Some(_), Some(_)) => {
                return Err(
                    "give gamma (exponential inversion) or radius (spherical flipping), not both".into(),
                )
            }
            (None, Some(radius)) => Inversion::SphericalFlip { radius },
            (Some(gamma), None) => Inversion::Exponential { gamma },
            (None, None) => {
                // The noise measured at load (or by an earlier call), else now, once.
                let noise = noise_of(&self.points, &mut self.noise);
                Inversion::Exponential {
                    gamma: pitsil_core::gamma::auto_gamma_with(&self.points, viewpoint, &noise),
                }
            }
        };
        pitsil_core::hpr(&self.points, viewpoint, inversion).map_err(|e| e.to_string())
    }

    /// [`Cloud::reduce`] with Rust errors.
    pub fn try_reduce(&self, viewpoint: DVec3, options: &Options) -> Result<Reduction, String> {
        pitsil_core::reduce(&self.points, viewpoint, &options.inner)
            .map(|inner| Reduction { inner })
            .map_err(|e| e.to_string())
    }
}

#[wasm_bindgen]
impl Cloud {
    /// A cloud from a `Float64Array` of xyz triples.
    #[wasm_bindgen(js_name = fromF64)]
    pub fn from_f64(positions: &[f64]) -> Result<Cloud, JsError> {
        chunks(positions)
            .map(Cloud::from_points)
            .map_err(|m| JsError::new(&m))
    }

    /// A cloud from a `Float32Array` of xyz triples (widened exactly to float64).
    #[wasm_bindgen(js_name = fromF32)]
    pub fn from_f32(positions: &[f32]) -> Result<Cloud, JsError> {
        chunks(positions)
            .map(Cloud::from_points)
            .map_err(|m| JsError::new(&m))
    }

    /// Number of points.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> u32 {
        self.points.len() as u32
    }

    /// The whole reduction seen from `(x, y, z)`, on this thread.
    pub fn reduce(&self, x: f64, y: f64, z: f64, options: &Options) -> Result<Reduction, JsError> {
        self.try_reduce(DVec3::new(x, y, z), options)
            .map_err(|m| JsError::new(&m))
    }

    /// Hidden point removal from `(x, y, z)`, as `pitsil visible`: Katz 2007 spherical flipping
    /// when `radius` is given, else the exponential inversion of exponent `gamma` (< 0), automatic
    /// from the angular density when `gamma` is `undefined`. The visible points' indices, ascending.
    pub fn visible(
        &mut self,
        x: f64,
        y: f64,
        z: f64,
        gamma: Option<f64>,
        radius: Option<f64>,
    ) -> Result<Vec<u32>, JsError> {
        self.try_visible(DVec3::new(x, y, z), gamma, radius)
            .map_err(|m| JsError::new(&m))
    }

    /// Indices of the convex hull's vertices, ascending.
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// use pitsil_wasm::Cloud;
    /// let mut pts: Vec<DVec3> = (0..8).map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64)).collect();
    /// pts.push(DVec3::splat(0.5));
    /// let c = Cloud::from_points(pts);
    /// assert_eq!(c.hull_vertices().ok().unwrap(), (0..8).collect::<Vec<u32>>());
    /// ```
    #[wasm_bindgen(js_name = hullVertices)]
    pub fn hull_vertices(&self) -> Result<Vec<u32>, JsError> {
        pitsil_core::hull_vertices(&self.points).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Step 1 of a split reduction: the γv that `options` asks for from `(x, y, z)`.
    /// Throws when an option is out of range.
    #[wasm_bindgen(js_name = resolveGamma)]
    pub fn resolve_gamma(&mut self, x: f64, y: f64, z: f64, options: &Options) -> Result<f64, JsError> {
        options.validate()?;
        let (points, cached) = (&self.points, &mut self.noise);
        Ok(core_reduce::resolve_gamma_with(
            points,
            DVec3::new(x, y, z),
            &options.inner,
            || noise_of(points, cached),
        ))
    }

    /// Step 2 (in every worker that runs hulls of this view, e.g. while another computes γv):
    /// the points in direction order about `(x, y, z)`, kept for the hulls of that viewpoint
    /// ([`view::ViewRays`]). The other steps prepare the view themselves when it is not.
    #[wasm_bindgen(js_name = prepareView)]
    pub fn prepare_view(&mut self, x: f64, y: f64, z: f64) -> Result<(), JsError> {
        self.try_prepare_view(DVec3::new(x, y, z))
            .map_err(|m| JsError::new(&m))
    }

    /// The rays of the view last prepared, four numbers per position (direction, then `ln r`),
    /// for [`Cloud::set_view`] of another cloud of the same points (another worker).
    #[wasm_bindgen(js_name = viewRays)]
    pub fn view_rays(&self) -> Vec<f64> {
        self.view.rays_flat()
    }

    /// The point at each position of the view last prepared (see [`Cloud::view_rays`]).
    #[wasm_bindgen(js_name = viewOrder)]
    pub fn view_order(&self) -> Vec<u32> {
        self.view.order().to_vec()
    }

    /// Step 2 without computing it: the view from `(x, y, z)` as another cloud of the same
    /// points prepared it ([`Cloud::view_rays`], [`Cloud::view_order`]).
    #[wasm_bindgen(js_name = setView)]
    pub fn set_view(&mut self, x: f64, y: f64, z: f64, rays: &[f64], order: &[u32]) -> Result<(), JsError> {
        self.view
            .set_parts(self.points.len(), DVec3::new(x, y, z), rays, order)
            .map_err(|m| JsError::new(&m))
    }

    /// Step 3: `V`, the visible set (ascending indices; every point in range mode).
    #[wasm_bindgen(js_name = visibleSet)]
    pub fn visible_set(
        &mut self,
        x: f64,
        y: f64,
        z: f64,
        gamma_v: f64,
        options: &Options,
    ) -> Result<Vec<u32>, JsError> {
        self.try_visible_set(DVec3::new(x, y, z), gamma_v, options)
            .map_err(|m| JsError::new(&m))
    }

    /// Step 4 (one per job, in any worker): the hull set of job `job` (0-based, see
    /// [`job_count`]), indices ascending. `visible` is `V` of step 3 (ascending indices); the
    /// pit jobs do not read it (an empty array will do).
    #[wasm_bindgen(js_name = jobSet)]
    #[allow(clippy::too_many_arguments)]
    pub fn job_set(
        &mut self,
        x: f64,
        y: f64,
        z: f64,
        gamma_v: f64,
        visible: &[u32],
        options: &Options,
        job: u32,
    ) -> Result<Vec<u32>, JsError> {
        self.try_job_set(DVec3::new(x, y, z), gamma_v, visible, options, job)
            .map_err(|m| JsError::new(&m))
    }

    /// Step 5: combines `V` (ascending indices) and the jobs' sets into the result. The sets are
    /// concatenated in job order in `set_data` (a `Uint32Array`), with `set_lengths[k]`
    /// indices for job `k`.
    pub fn combine(
        &self,
        options: &Options,
        gamma_v: f64,
        visible: &[u32],
        set_data: &[u32],
        set_lengths: &[u32],
    ) -> Result<Reduction, JsError> {
        split_sets(set_data, set_lengths)
            .and_then(|sets| self.try_combine(options, gamma_v, visible, &sets))
            .map_err(|m| JsError::new(&m))
    }

    /// The cloud's noise at two scales, which the automatic γv and pit levels read, as
    /// `[ratio, coarse_ratio]` ([`NoiseScale`]): measured at the first call (a worker calls it
    /// when the cloud is loaded, so that no view waits for it).
    #[wasm_bindgen(js_name = noiseScale)]
    pub fn noise_scale(&mut self) -> Vec<f64> {
        let n = self.noise();
        vec![n.ratio, n.coarse_ratio]
    }

    /// Gives the cloud the noise that [`Cloud::noise_scale`] of another cloud of the same
    /// points returned (a worker that reloads a cloud another one measured), so that it is not
    /// measured again. Any other value changes the automatic γv and pit levels.
    #[wasm_bindgen(js_name = setNoiseScale)]
    pub fn set_noise_scale(&mut self, scale: &[f64]) -> Result<(), JsError> {
        self.set_noise(scale).map_err(|m| JsError::new(&m))
    }
}

/// Number of cascade jobs of `options` (pit levels first, then silhouette levels).
#[wasm_bindgen(js_name = jobCount)]
pub fn job_count(options: &Options) -> u32 {
    core_reduce::cascade_jobs(&options.inner).len() as u32
}

/// A short name of job `job`: `"pit 1"`, `"silhouette 2"`, ... (for progress messages).
#[wasm_bindgen(js_name = jobName)]
pub fn job_name(options: &Options, job: u32) -> Result<String, JsError> {
    match job_at(options, job).map_err(|m| JsError::new(&m))? {
        CascadeJob::Pit(j) => Ok(format!("pit {}", j + 1)),
        CascadeJob::Sil(j) => Ok(format!("silhouette {}", j + 1)),
    }
}

/// The preview subsample of a cloud of `n` points (`pitsil_core::progressive::preview_indices`):
/// `⌈n / factor⌉` ascending indices, the same for every viewpoint (`seed` is a `BigInt` in JS).
#[wasm_bindgen(js_name = previewIndices)]
pub fn preview_indices(n: u32, factor: u32, seed: u64) -> Vec<u32> {
    pitsil_core::progressive::preview_indices(n as usize, factor as usize, seed)
}

/// A point cloud read from a file's bytes by [`read_cloud`].
#[wasm_bindgen]
pub struct LoadedCloud {
    inner: pitsil_io::Cloud,
}

#[wasm_bindgen]
impl LoadedCloud {
    /// Every record's xyz, interleaved, in file order (NaN where a record has no valid point).
    #[wasm_bindgen(getter)]
    pub fn positions(&self) -> Vec<f64> {
        self.inner.positions.iter().flatten().copied().collect()
    }
    /// Number of records.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> u32 {
        self.inner.positions.len() as u32
    }
    /// The records with finite coordinates (the points `pitsil reduce` reduces), xyz
    /// interleaved, in file order.
    ///
    /// ```
    /// let c = pitsil_wasm::read_cloud("a.xyz", b"1 2 3\nnan 0 0\n4 5 6\n").ok().unwrap();
    /// assert_eq!(c.length(), 3);
    /// assert_eq!(c.finite_positions(), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    /// assert_eq!(c.file_indices(), vec![0, 2]);
    /// ```
    #[wasm_bindgen(getter, js_name = finitePositions)]
    pub fn finite_positions(&self) -> Vec<f64> {
        self.finite_records().flat_map(|(_, p)| *p).collect()
    }
    /// The file index (record number) of each point of [`LoadedCloud::finite_positions`]: what
    /// maps a result's indices to the CLI's `--indices`.
    #[wasm_bindgen(getter, js_name = fileIndices)]
    pub fn file_indices(&self) -> Vec<u32> {
        self.finite_records().map(|(i, _)| i as u32).collect()
    }
    /// The format's short name (`ply`, `xyz`, `pcd`, ...).
    #[wasm_bindgen(getter)]
    pub fn format(&self) -> String {
        self.inner.format.name().to_string()
    }
    /// The sensor position stated by the file (PCD `VIEWPOINT`, ...), if any.
    #[wasm_bindgen(getter)]
    pub fn viewpoint(&self) -> Option<Vec<f64>> {
        self.inner.viewpoint().map(|v| v.to_vec())
    }
    /// The file's up axis as `pitsil info` reports it (`"z"` for LAS/LAZ, E57, PTX and KITTI
    /// `.bin`; from the sensor orientation for PCD; `"y"` for the others).
    ///
    /// ```
    /// let c = pitsil_wasm::read_cloud("a.xyz", b"1 2 3\n4 5 6\n").ok().unwrap();
    /// assert_eq!(c.up(), "y");
    /// ```
    #[wasm_bindgen(getter)]
    pub fn up(&self) -> String {
        self.inner.up().as_str().to_string()
    }
}

impl LoadedCloud {
    /// The records whose three coordinates are finite, with their file indices.
    fn finite_records(&self) -> impl Iterator<Item = (usize, &[f64; 3])> {
        self.inner
            .positions
            .iter()
            .enumerate()
            .filter(|(_, p)| p.iter().all(|c| c.is_finite()))
    }
}

/// [`read_cloud`] with Rust errors.
pub fn try_read_cloud(name: &str, bytes: &[u8]) -> Result<pitsil_io::Cloud, String> {
    let path = Path::new(name);
    let format = pitsil_io::Format::from_path(path).ok_or_else(|| {
        format!("{name}: unknown point-cloud format (use .ply, .xyz, .txt, .csv, .pts, .obj, .off, .ptx, .pcd or .bin, optionally .gz)")
    })?;
    let mut opts = pitsil_io::ReadOptions::default();
    if format == pitsil_io::Format::Bin && name.to_ascii_lowercase().ends_with(".pcd.bin") {
        opts.bin_columns = Some(5);
    }
    pitsil_io::read_bytes(path, bytes, format, &opts).map_err(|e| e.to_string())
}

/// Reads a point-cloud file's bytes with the CLI's readers; the format comes from `name`'s
/// extension as in the CLI. Throws the reader's message for a bad file.
#[wasm_bindgen(js_name = readCloud)]
pub fn read_cloud(name: &str, bytes: &[u8]) -> Result<LoadedCloud, JsError> {
    try_read_cloud(name, bytes)
        .map(|inner| LoadedCloud { inner })
        .map_err(|m| JsError::new(&m))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bumpy_sphere(n: usize) -> Vec<DVec3> {
        (0..n)
            .map(|i| {
                let t = i as f64 * 2.399963;
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
                DVec3::new(r * t.cos(), r * t.sin(), z)
            })
            .collect()
    }

    #[test]
    fn levels_need_one_tone_each() {
        let mut o = Options::new();
        assert!(o.try_set_pit_levels(&[0.1, 0.2], &[1.0]).is_err());
        assert_eq!(o.pit_e().len(), o.core().pit_levels.len());
        assert_eq!(o.sil_tones().len(), o.core().sil_levels.len());
        assert_eq!(o.gamma_v(), None);
        o.try_set_sil_levels(&[0.5], &[1.0]).unwrap();
        assert_eq!(o.sil_e(), vec![0.5]);
        assert_eq!(o.core().sil_levels, vec![Level::new(0.5, 1.0)]);
        assert!(!o.core().parallel);
    }

    #[test]
    fn interleaved_length_checked() {
        assert!(chunks(&[1.0f64, 2.0]).is_err());
        let p = chunks(&[1.0f32, 2.0, 3.0]).unwrap();
        assert_eq!(p, vec![DVec3::new(1.0, 2.0, 3.0)]);
    }

    #[test]
    fn combine_checks_shapes() {
        let o = Options::new();
        let c = Cloud::from_points(bumpy_sphere(2));
        assert!(split_sets(&[0], &[0; 6]).unwrap_err().contains("add up to 0"));
        assert_eq!(
            split_sets(&[4, 5, 6], &[1, 0, 2]).unwrap(),
            vec![vec![4], vec![], vec![5, 6]]
        );
        let e = c.try_combine(&o, -1e-5, &[0, 1], &[vec![0]]).unwrap_err();
        assert!(e.contains("1 job sets given"), "{e}");
        let e = c.try_combine(&o, -1e-5, &[0, 2], &vec![vec![]; 6]).unwrap_err();
        assert!(e.contains("index 2"), "{e}");
        let r = c.try_combine(&o, -1e-5, &[0, 1], &vec![vec![]; 6]).unwrap();
        assert_eq!(r.core().visible, vec![true, true]);
    }

    #[test]
    fn bad_job_index() {
        let o = Options::new();
        let mut c = Cloud::from_points(bumpy_sphere(10));
        let e = c.try_job_set(DVec3::splat(5.0), -1e-5, &[], &o, 6).unwrap_err();
        assert!(e.contains("6 jobs"), "{e}");
        let e = c
            .try_job_set(DVec3::splat(5.0), -1e-5, &[3, 10], &o, 3)
            .unwrap_err();
        assert!(e.contains("index 10"), "{e}");
        let e = c.try_job_set(DVec3::NAN, -1e-5, &[], &o, 0).unwrap_err();
        assert!(e.contains("viewpoint"), "{e}");
        let mut bad = bumpy_sphere(10);
        bad[7].y = f64::INFINITY;
        let e = Cloud::from_points(bad)
            .try_visible_set(DVec3::splat(5.0), -1e-5, &o)
            .unwrap_err();
        assert!(e.contains('7'), "{e}");
    }

    #[test]
    fn reads_like_the_cli() {
        let ply = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0.1 2 3\n4 5 nan\n";
        let c = try_read_cloud("a.ply", ply).unwrap();
        assert_eq!(c.positions[0], [0.1f32 as f64, 2.0, 3.0]);
        assert!(c.positions[1][2].is_nan());
        let e = try_read_cloud("a.xyz", b"1 2\n").unwrap_err();
        assert!(e.contains("a.xyz"), "{e}");
        assert!(try_read_cloud("a.las", b"x").is_err());
        assert!(try_read_cloud("a.foo", b"x").unwrap_err().contains("unknown"));
    }

    #[test]
    fn visible_chooses_the_inversion_like_the_cli() {
        let mut c = Cloud::from_points(bumpy_sphere(500));
        let vp = DVec3::new(0.0, 0.0, 4.0);
        let auto = c.try_visible(vp, None, None).unwrap();
        let g = pitsil_core::gamma::auto_gamma(c.points(), vp);
        assert_eq!(auto, c.try_visible(vp, Some(g), None).unwrap());
        // The far hemisphere is hidden.
        assert!(auto.len() > 50 && auto.len() < 400, "{}", auto.len());
        assert!(auto.iter().all(|&i| c.points()[i as usize].z > -0.2));
        let flip = c.try_visible(vp, None, Some(100.0)).unwrap();
        assert!(!flip.is_empty() && flip.len() < 500);
        let e = c.try_visible(vp, Some(g), Some(1.0)).unwrap_err();
        assert!(e.contains("not both"), "{e}");
        assert!(c.try_visible(vp, Some(0.5), None).is_err());
    }

    #[test]
    fn loaded_cloud_drops_non_finite_records_like_the_cli() {
        let xyz = b"1 2 3\n4 nan 6\n7 8 9\ninf 0 0\n";
        let c = LoadedCloud {
            inner: try_read_cloud("a.xyz", xyz).unwrap(),
        };
        assert_eq!(c.length(), 4);
        assert_eq!(c.file_indices(), vec![0, 2]);
        assert_eq!(c.finite_positions(), vec![1.0, 2.0, 3.0, 7.0, 8.0, 9.0]);
    }

    /// The split pipeline (what the workers run) equals the one-call reduction, with each job
    /// in a cloud of its own (as in another worker) or all in one, for automatic and fixed γv,
    /// for a noisy cloud (whose pit levels the noise ratio weakens) and in range mode.
    #[test]
    fn split_equals_reduce() {
        let clean = bumpy_sphere(3000);
        let u = |i: usize| pitsil_core::rng::uniform(3, i as u64);
        let noisy: Vec<DVec3> = bumpy_sphere(30_000)
            .into_iter()
            .enumerate()
            .map(|(i, p)| p * (1.0 + 0.02 * (u(3 * i) + u(3 * i + 1) + u(3 * i + 2) - 1.5)))
            .collect();
        let vp = DVec3::new(0.3, 0.2, 5.0);
        let mut fixed = Options::new();
        fixed.set_gamma_v(Some(-1e-4));
        let mut range = Options::new();
        range.set_range(true);
        let mut noisy_differs = false;
        for (pts, mut o) in [
            (&clean, Options::new()),
            (&noisy, Options::new()),
            (&clean, fixed),
            (&clean, range),
        ] {
            o.inner.seed = 11;
            let mut c = Cloud::from_points(pts.clone());
            let whole = c.try_reduce(vp, &o).unwrap();
            let g = core_reduce::resolve_gamma(c.points(), vp, o.core());
            let v = c.try_visible_set(vp, g, &o).unwrap();
            let mut sets = Vec::new();
            for k in 0..job_count(&o) {
                let set = c.try_job_set(vp, g, &v, &o, k).unwrap();
                // In another worker, half of them given the noise measured here.
                let mut other = Cloud::from_points(pts.clone());
                if k % 2 == 0 {
                    other.set_noise(&c.noise_scale()).unwrap();
                }
                assert_eq!(other.try_job_set(vp, g, &v, &o, k).unwrap(), set);
                assert!(set.windows(2).all(|w| w[0] < w[1]));
                sets.push(set);
            }
            let split = c.try_combine(&o, g, &v, &sets).unwrap();
            assert_eq!(split.core(), whole.core());
            assert!(!whole.core().selected_indices.is_empty());
            let labels = whole.labels();
            for &i in &whole.core().selected_indices {
                assert_ne!(labels[i as usize] & LABEL_SELECTED, 0);
            }
            let aware = pitsil_core::gamma::noise_aware_options(pts, o.core(), g);
            noisy_differs |= aware != *o.core();
        }
        assert!(noisy_differs, "the noisy cloud should weaken the pit levels");
    }
}
