//! [`Cloud`]: the points with reusable hull buffers, the rays of the last view and the cloud's
//! noise; the whole reduction, HPR, the hull, and the per-job pieces of the worker pool.

use crate::jobs::job_at;
use crate::view::ViewRays;
use crate::{Options, Reduction};
use pitsil_core::noise::NoiseScale;
use pitsil_core::operators::OperatorContext;
use pitsil_core::reduce as core_reduce;
use pitsil_core::{DVec3, Inversion};
use wasm_bindgen::prelude::*;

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

pub(crate) fn chunks<T: Copy + Into<f64>>(positions: &[T]) -> Result<Vec<DVec3>, String> {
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

/// The sets concatenated in `set_data`, `set_lengths[k]` indices for set `k`.
pub(crate) fn split_sets(set_data: &[u32], set_lengths: &[u32]) -> Result<Vec<Vec<u32>>, String> {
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
            [ratio, coarse_ratio] if (NoiseScale { ratio, coarse_ratio }).is_valid() => {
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
        options.core().validate().map_err(|e| e.to_string())?;
        self.try_prepare_view(viewpoint)?;
        // The field `reduce` varies the automatic γv by (measured again here: this step may run
        // in another worker than the one that resolved γv).
        let (points, cached) = (&self.points, &mut self.noise);
        let field =
            core_reduce::visible_field(points, viewpoint, options.core(), || noise_of(points, cached));
        self.view
            .visible_set(&mut self.ctx, gamma_v, field.as_ref(), options.core())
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
        options.core().validate().map_err(|e| e.to_string())?;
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
        let aware = pitsil_core::gamma::noise_aware_options_with(noise, options.core(), gamma_v);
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
        let jobs = core_reduce::cascade_jobs(options.core()).len();
        if sets.len() != jobs {
            return Err(format!(
                "{} job sets given, but these options have {jobs} jobs",
                sets.len()
            ));
        }
        let mask = mask_from_indices(visible, self.points.len())?;
        Ok(Reduction {
            inner: core_reduce::combine(options.core(), gamma_v, mask, sets),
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
                // The noise measured at load (or by an earlier call), else now, once; the visible
                // set `reduce` takes (on a noisy cloud, varied by the γ field).
                let noise = noise_of(&self.points, &mut self.noise);
                return pitsil_core::reduce::auto_visible_with(&self.points, viewpoint, &noise)
                    .map(|(_, v)| v)
                    .map_err(|e| e.to_string());
            }
        };
        pitsil_core::hpr(&self.points, viewpoint, inversion).map_err(|e| e.to_string())
    }

    /// [`Cloud::reduce`] with Rust errors.
    pub fn try_reduce(&self, viewpoint: DVec3, options: &Options) -> Result<Reduction, String> {
        pitsil_core::reduce(&self.points, viewpoint, options.core())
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
    /// from the angular density when `gamma` is `undefined` (then the visible set `reduce` takes:
    /// on a noisy cloud, γv varied over the directions, `pitsil_core::gamma::GammaField`). The
    /// visible points' indices, ascending.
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
            options.core(),
            || noise_of(points, cached),
        ))
    }

    /// Step 2 (in every worker that runs hulls of this view, e.g. while another computes γv):
    /// the points in direction order about `(x, y, z)`, kept for the hulls of that viewpoint
    /// ([`ViewRays`]). The other steps prepare the view themselves when it is not.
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
    /// [`job_count`](crate::job_count)), indices ascending. `visible` is `V` of step 3 (ascending indices); the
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
