//! The hulls of one view of a cloud, as the workers of the pool run them: the points in
//! direction order about the viewpoint, as directions and log-distances (computed once per view
//! and read by every hull of that view), and the cascade's hulls on them.
//!
//! Every inversion about the viewpoint keeps directions, so one direction order serves all the
//! hulls of a view, and `ln r` is computed once per point instead of once per hull. The hulls
//! are [`OperatorContext::hull_of_log_polar`], the one the core's cascade runs, with the pit
//! exponents [`pitsil_core::reduce::job_gamma`] gives for the noise-aware options of
//! [`pitsil_core::gamma::noise_aware_options_with`]: so [`pitsil_core::reduce::combine`] of
//! these sets equals [`pitsil_core::reduce()`]. (The core's cascade runs its hulls on the
//! distinct points; a hull reports every exact duplicate of a vertex, so the sets are the same.)

use pitsil_core::gamma::GammaField;
use pitsil_core::hull::direction_order;
use pitsil_core::inversion::{log_polar_of_indices, LogPolar};
use pitsil_core::operators::{OperatorContext, OperatorError};
use pitsil_core::reduce::{checked_job_gamma, CascadeJob};
use pitsil_core::{DVec3, ReduceOptions};

/// The points of a cloud seen from one viewpoint, in direction order. The buffers are reused
/// from one view to the next.
#[derive(Default)]
pub struct ViewRays {
    /// The viewpoint the rays are for (`None` before the first [`ViewRays::fill`]).
    viewpoint: Option<DVec3>,
    /// The point at each position.
    order: Vec<u32>,
    /// Direction and log-distance of the point at each position.
    rays: Vec<LogPolar>,
    /// Position of each point.
    position: Vec<u32>,
}

impl ViewRays {
    /// The rays of `points` from `viewpoint` (finite), unless they are already for that viewpoint.
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
    /// let mut view = pitsil_wasm::view::ViewRays::default();
    /// view.fill(&pts, DVec3::splat(3.0));
    /// assert_eq!(view.viewpoint(), Some(DVec3::splat(3.0)));
    /// ```
    pub fn fill(&mut self, points: &[DVec3], viewpoint: DVec3) {
        if self.viewpoint == Some(viewpoint) && self.position.len() == points.len() {
            return;
        }
        self.order = direction_order(points, viewpoint);
        // Every ray and position is written below (the order is a permutation): resized, not
        // cleared, so that a view of the same cloud does not write them twice.
        self.rays.resize(points.len(), LogPolar::default());
        log_polar_of_indices(points, &self.order, viewpoint, &mut self.rays);
        self.position.resize(points.len(), 0);
        for (k, &i) in self.order.iter().enumerate() {
            self.position[i as usize] = k as u32;
        }
        self.viewpoint = Some(viewpoint);
    }

    /// The viewpoint of the rays, if filled.
    pub fn viewpoint(&self) -> Option<DVec3> {
        self.viewpoint
    }

    /// The rays as four numbers per position (direction x, y, z, then `ln r`): with
    /// [`ViewRays::order`], what [`ViewRays::set_parts`] takes to give another cloud of the same
    /// points these rays without computing them again (another worker).
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// use pitsil_wasm::view::ViewRays;
    /// let pts = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
    /// let (mut a, mut b) = (ViewRays::default(), ViewRays::default());
    /// a.fill(&pts, DVec3::splat(3.0));
    /// let (rays, order) = (a.rays_flat(), a.order().to_vec());
    /// assert_eq!((rays.len(), order.len()), (16, 4));
    /// b.set_parts(4, DVec3::splat(3.0), &rays, &order).unwrap();
    /// assert_eq!((b.rays_flat(), b.order()), (rays, &order[..]));
    /// assert!(b.set_parts(4, DVec3::splat(3.0), &[0.0; 16], &[0, 1, 1, 2]).is_err());
    /// ```
    pub fn rays_flat(&self) -> Vec<f64> {
        self.rays
            .iter()
            .flat_map(|r| [r.dir.x, r.dir.y, r.dir.z, r.ln_r])
            .collect()
    }

    /// The point at each position (direction order about the viewpoint).
    ///
    /// ```
    /// use pitsil_core::DVec3;
    /// let mut view = pitsil_wasm::view::ViewRays::default();
    /// view.fill(&[DVec3::X, DVec3::new(1.0, 0.01, 0.0)], DVec3::ZERO);
    /// assert_eq!(view.order().len(), 2);
    /// ```
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Takes the rays of `n` points from `viewpoint` as [`ViewRays::rays_flat`] and
    /// [`ViewRays::order`] of another cloud of the same points give them. Errors unless `order` is a permutation of `0..n` and `rays`
    /// has four numbers per point (the rays are then unset).
    pub fn set_parts(
        &mut self,
        n: usize,
        viewpoint: DVec3,
        rays: &[f64],
        order: &[u32],
    ) -> Result<(), String> {
        self.viewpoint = None;
        if order.len() != n || rays.len() != 4 * n {
            return Err(format!(
                "the rays of a view of {n} points need {n} positions and {} numbers, not {} and {}",
                4 * n,
                order.len(),
                rays.len()
            ));
        }
        self.position.clear();
        self.position.resize(n, u32::MAX);
        for (k, &i) in order.iter().enumerate() {
            match self.position.get_mut(i as usize) {
                Some(p) if *p == u32::MAX => *p = k as u32,
                _ => {
                    return Err(format!(
                        "the order of a view is not a permutation (entry {k} is {i})"
                    ))
                }
            }
        }
        self.order.clear();
        self.order.extend_from_slice(order);
        self.rays.clear();
        self.rays.extend(rays.chunks_exact(4).map(|c| LogPolar {
            dir: DVec3::new(c[0], c[1], c[2]),
            ln_r: c[3],
        }));
        self.viewpoint = Some(viewpoint);
        Ok(())
    }

    /// The points (ascending indices) whose images under the exponential inversion of exponent
    /// `gamma` are vertices of the hull with the viewpoint: of every point, or of the points
    /// `subset` holds (ascending indices) when given. An image out of range names its point.
    ///
    /// ```
    /// use pitsil_core::{hpr, operators::OperatorContext, DVec3, Inversion};
    /// let pts: Vec<DVec3> = (0..500)
    ///     .map(|i| { let t = i as f64 * 2.4; let z = 1.0 - i as f64 / 250.0; let r = (1.0 - z * z).sqrt();
    ///                DVec3::new(r * t.cos(), r * t.sin(), z) })
    ///     .collect();
    /// let c = DVec3::new(0.0, 0.0, 4.0);
    /// let mut view = pitsil_wasm::view::ViewRays::default();
    /// view.fill(&pts, c);
    /// let mut ctx = OperatorContext::new();
    /// let v = view.hull(&mut ctx, -1e-3, None).unwrap();
    /// assert_eq!(v, hpr(&pts, c, Inversion::Exponential { gamma: -1e-3 }).unwrap());
    /// // Of a subset: the hull of those points alone.
    /// let half: Vec<u32> = (0..250).collect();
    /// let sub: Vec<DVec3> = pts[..250].to_vec();
    /// assert_eq!(view.hull(&mut ctx, -1e-3, Some(&half)).unwrap(), hpr(&sub, c, Inversion::Exponential { gamma: -1e-3 }).unwrap());
    /// ```
    pub fn hull(
        &self,
        ctx: &mut OperatorContext,
        gamma: f64,
        subset: Option<&[u32]>,
    ) -> Result<Vec<u32>, OperatorError> {
        self.hull_on(ctx, gamma, subset, None)
    }

    /// [`ViewRays::hull`], of every ray varied by `field` when one is given (then `subset` is
    /// `None`).
    fn hull_on(
        &self,
        ctx: &mut OperatorContext,
        gamma: f64,
        subset: Option<&[u32]>,
        field: Option<&GammaField>,
    ) -> Result<Vec<u32>, OperatorError> {
        // A subset is read in direction order, as the whole cloud is.
        let positions: Option<Vec<u32>> = subset.map(|s| {
            let mut p: Vec<u32> = s.iter().map(|&i| self.position[i as usize]).collect();
            p.sort_unstable();
            p
        });
        let point_at = |k: u32| {
            let k = positions.as_ref().map_or(k, |p| p[k as usize]);
            self.order[k as usize]
        };
        let set = match field {
            Some(field) => ctx.hull_of_log_polar_varied(&self.rays, gamma, field),
            None => ctx.hull_of_log_polar(&self.rays, gamma, positions.as_deref()),
        };
        let set = set.map_err(|e| match e {
            OperatorError::ImageOutOfRange { index } => OperatorError::ImageOutOfRange {
                index: point_at(index as u32) as usize,
            },
            e => e,
        })?;
        let mut out: Vec<u32> = set.into_iter().map(point_at).collect();
        out.sort_unstable();
        Ok(out)
    }

    /// `V` (ascending indices): the hull of every point with exponent `gamma_v`, varied by
    /// `field` when given (the automatic γv on a noisy cloud,
    /// [`pitsil_core::reduce::visible_field`]), or every point in range mode.
    ///
    /// ```
    /// use pitsil_core::{operators::OperatorContext, DVec3, ReduceOptions};
    /// let pts = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE, DVec3::splat(0.5)];
    /// let mut view = pitsil_wasm::view::ViewRays::default();
    /// view.fill(&pts, DVec3::splat(5.0));
    /// let range = ReduceOptions::default().with_range(true);
    /// assert_eq!(view.visible_set(&mut OperatorContext::new(), -1e-3, None, &range).unwrap(), vec![0, 1, 2, 3, 4]);
    /// ```
    pub fn visible_set(
        &self,
        ctx: &mut OperatorContext,
        gamma_v: f64,
        field: Option<&GammaField>,
        options: &ReduceOptions,
    ) -> Result<Vec<u32>, OperatorError> {
        if options.range {
            return Ok((0..self.position.len() as u32).collect());
        }
        self.hull_on(ctx, gamma_v, None, field)
    }

    /// The hull set (ascending indices) of `job` with the noise-aware `options` (those
    /// [`pitsil_core::gamma::noise_aware_options_with`] gives for `gamma_v`): pit levels are
    /// hulls of every point, silhouette levels hulls of `visible` (`V`, ascending indices; every
    /// point in range mode).
    ///
    /// ```
    /// use pitsil_core::{operators::OperatorContext, reduce::CascadeJob, DVec3, ReduceOptions};
    /// let pts: Vec<DVec3> = (0..400)
    ///     .map(|i| { let t = i as f64 * 2.4; let z = 1.0 - i as f64 / 200.0; let r = (1.0 - z * z).sqrt();
    ///                DVec3::new(r * t.cos(), r * t.sin(), z) * (1.0 + 0.1 * (5.0 * t).sin()) })
    ///     .collect();
    /// let (c, o) = (DVec3::new(0.0, 0.0, 3.0), ReduceOptions::default());
    /// let mut view = pitsil_wasm::view::ViewRays::default();
    /// view.fill(&pts, c);
    /// let mut ctx = OperatorContext::new();
    /// let v = view.visible_set(&mut ctx, -1e-3, None, &o).unwrap();
    /// let sil = view.job_set(&mut ctx, -1e-3, &v, &o, CascadeJob::Sil(0)).unwrap();
    /// assert!(!sil.is_empty() && sil.iter().all(|i| v.binary_search(i).is_ok()));
    /// // A silhouette exponent outside (0, 1) is an error, not a hull.
    /// assert!(view.job_set(&mut ctx, -2.0, &v, &o, CascadeJob::Sil(0)).is_err());
    /// ```
    pub fn job_set(
        &self,
        ctx: &mut OperatorContext,
        gamma_v: f64,
        visible: &[u32],
        options: &ReduceOptions,
        job: CascadeJob,
    ) -> Result<Vec<u32>, OperatorError> {
        let g = checked_job_gamma(gamma_v, options, job)?;
        match job {
            CascadeJob::Sil(_) if !options.range => self.hull(ctx, g, Some(visible)),
            _ => self.hull(ctx, g, None),
        }
    }
}
