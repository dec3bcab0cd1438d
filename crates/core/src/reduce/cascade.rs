//! The hulls of one view: the distinct points in direction order about the viewpoint, as
//! directions and log-distances ([`LogPolar`]), read by every hull of the cascade; the hulls
//! scheduled on the workers, each taking a reused workspace; the sets combined per input point.
//!
//! Every inversion about the viewpoint keeps directions, so one direction order serves all
//! seven hulls (each reads its input in sequence), and `ln r` is computed once per point
//! instead of once per hull. Each worker keeps its workspace (images, faces, insertion order)
//! from one hull to the next, and a [`super::CloudReducer`] keeps them from one view to the next:
//! their pages stay mapped, so later hulls do not fault in fresh memory.

use super::distinct::Distinct;
use super::{
    cascade_jobs, checked_job_gamma, combine_with, CascadeJob, Control, ReduceError, ReduceOptions,
    Reduction, SetMembers,
};
use crate::gamma::GammaField;
use crate::inversion::{log_polar_of_indices, LogPolar};
use crate::operators::{OperatorContext, OperatorError};
use crate::parallel::{self, join, workers};
use crate::HullError;
use glam::DVec3;
use std::sync::Mutex;

/// Operator workspaces shared by the workers: a hull takes one (a new one if none is free) and
/// gives it back, so there are never more than the number of hulls running at once.
#[derive(Default)]
pub(crate) struct Workspaces(Mutex<Vec<OperatorContext>>);

impl Workspaces {
    fn with<R>(&self, f: impl FnOnce(&mut OperatorContext) -> R) -> R {
        let taken = self.0.lock().unwrap_or_else(|e| e.into_inner()).pop();
        let mut ctx = taken.unwrap_or_default();
        let r = f(&mut ctx);
        self.0.lock().unwrap_or_else(|e| e.into_inner()).push(ctx);
        r
    }
}

/// The distinct points seen from one viewpoint, in direction order.
#[derive(Default)]
pub(crate) struct ViewRays {
    /// Direction and log-distance of the distinct point at each position.
    rays: Vec<LogPolar>,
    /// The first input point of the distinct point at each position.
    order: Vec<u32>,
    /// Position of each input point (of its distinct point).
    position: Vec<u32>,
}

impl ViewRays {
    /// `Distinct::table_slots(n)` words of memory that [`ViewRays::fill`] fills later, lent to
    /// [`Distinct::of`] for its hash table (so that the table does not touch fresh pages).
    pub fn table_scratch(&mut self, n: usize) -> &mut [u64] {
        let words = Distinct::table_slots(n);
        let per_ray = std::mem::size_of::<LogPolar>() / std::mem::size_of::<u64>();
        self.rays.clear();
        // Room for the rays of every point, so that the fill does not move them.
        self.rays.reserve(n.max(words.div_ceil(per_ray)));
        self.rays.resize(words.div_ceil(per_ray), LogPolar::default());
        &mut bytemuck::cast_slice_mut(&mut self.rays)[..words]
    }

    /// Refills `self` for `viewpoint` from `order`, the direction order of the input points
    /// about it ([`crate::hull::direction_order_with`]; the buffers are reused), the per-point
    /// work on the thread pool when `parallel`. The order keeps the first occurrence of each
    /// distinct point: the sort is stable and first occurrences come in the order of the distinct
    /// points, so this is the direction order of the distinct points.
    pub fn fill(
        &mut self,
        points: &[DVec3],
        distinct: &Distinct,
        viewpoint: DVec3,
        order: Vec<u32>,
        parallel: bool,
    ) {
        self.order = order;
        self.order.retain(|&i| distinct.is_first(i as usize));
        let order = &self.order;
        self.rays.resize(order.len(), LogPolar::default());
        parallel::for_chunks(&mut self.rays, parallel, |start, rays| {
            log_polar_of_indices(points, &order[start..][..rays.len()], viewpoint, rays);
        });
        // Every position is written below: resized, not cleared.
        self.position.resize(points.len(), 0);
        for (k, &i) in order.iter().enumerate() {
            self.position[i as usize] = k as u32;
        }
        if order.len() < points.len() {
            // The duplicates take their first occurrence's position (set above, as is every
            // first occurrence's own).
            for i in 0..points.len() {
                self.position[i] = self.position[distinct.first_input(distinct.of_input(i))];
            }
        }
    }

    /// An error about position `k` names the first input point there.
    fn input_error(&self, e: OperatorError) -> ReduceError {
        match e {
            OperatorError::ImageOutOfRange { index } => OperatorError::ImageOutOfRange {
                index: self.order[index] as usize,
            }
            .into(),
            OperatorError::Hull(HullError::Cancelled) => ReduceError::Cancelled,
            e => e.into(),
        }
    }
}

/// A hull's set as positions (into the rays), in no particular order.
type HullSet = Result<Vec<u32>, OperatorError>;

/// The cascade of `options` on `rays` (made by [`ViewRays::fill`] for these points and
/// `viewpoint`), with γv already resolved and `field` the view's variation of it in the hull of
/// `V` ([`crate::reduce::visible_field`]).
pub(crate) fn run(
    points_len: usize,
    rays: &ViewRays,
    gamma_v: f64,
    field: Option<&GammaField>,
    options: &ReduceOptions,
    workspaces: &Workspaces,
    control: &Control,
) -> Result<Reduction, ReduceError> {
    let jobs = cascade_jobs(options);
    let n = rays.rays.len();
    // One hull of the rays (of `subset`, or of all of them varied by `field`): the cancellation
    // check before it, the progress tick after it.
    let hull_of = |gamma: f64, subset: Option<&[u32]>, field: Option<&GammaField>| -> HullSet {
        if control.cancel.is_some_and(|c| c.is_cancelled()) {
            return Err(OperatorError::Hull(HullError::Cancelled));
        }
        let set = workspaces.with(|ctx| {
            // Checked inside the hull too, every few thousand insertions.
            ctx.set_cancel(control.cancel.cloned());
            match field {
                Some(field) => ctx.hull_of_log_polar_varied(&rays.rays, gamma, field),
                None => ctx.hull_of_log_polar(&rays.rays, gamma, subset),
            }
        })?;
        (control.on_hull)();
        Ok(match subset {
            Some(s) => set.into_iter().map(|k| s[k as usize]).collect(),
            None => set,
        })
    };
    let hull = |gamma: f64, subset: Option<&[u32]>| hull_of(gamma, subset, None);
    let job = |v: Option<&[u32]>, job: CascadeJob| -> HullSet {
        let g = checked_job_gamma(gamma_v, options, job)?;
        match job {
            CascadeJob::Pit(_) => hull(g, None),
            // In range mode V is every point, so this is TPO of P.
            CascadeJob::Sil(_) => hull(g, v),
        }
    };
    let v_then_sils = |sils: &[CascadeJob]| -> Result<(Option<Vec<u32>>, Vec<HullSet>), OperatorError> {
        if options.range {
            if let Some(c) = control.cancel {
                if c.is_cancelled() {
                    return Err(OperatorError::Hull(HullError::Cancelled));
                }
            }
            (control.on_hull)();
            return Ok((None, run_jobs(sils, options.parallel, &|j| job(None, j))));
        }
        let mut v = hull_of(gamma_v, None, field)?;
        // The silhouette hulls read V in direction order.
        v.sort_unstable();
        let sets = run_jobs(sils, options.parallel, &|j| job(Some(&v), j));
        Ok((Some(v), sets))
    };
    let (pits, sils): (Vec<CascadeJob>, Vec<CascadeJob>) =
        jobs.iter().partition(|j| matches!(j, CascadeJob::Pit(_)));
    // The pit hulls do not need V: in parallel they start at once, beside V's hull.
    let (pit_sets, rest) = if options.parallel && workers() > 1 {
        join(
            true,
            || run_jobs(&pits, true, &|j| job(None, j)),
            || v_then_sils(&sils),
        )
    } else {
        let rest = v_then_sils(&sils);
        let pit_sets = match rest {
            Ok(_) => run_jobs(&pits, false, &|j| job(None, j)),
            Err(_) => Vec::new(),
        };
        (pit_sets, rest)
    };
    let (v, sil_sets) = rest.map_err(|e| rays.input_error(e))?;
    let mut in_v = vec![v.is_none(); n];
    for &k in v.iter().flatten() {
        in_v[k as usize] = true;
    }
    let visible: Vec<bool> = rays.position.iter().map(|&k| in_v[k as usize]).collect();
    drop(in_v);
    let sets = pit_sets
        .into_iter()
        .chain(sil_sets)
        .collect::<Result<Vec<Vec<u32>>, _>>()
        .map_err(|e| rays.input_error(e))?;
    debug_assert_eq!(visible.len(), points_len);
    let members = SetMembers::new(n, sets.iter().map(Vec::as_slice));
    Ok(combine_with(options, gamma_v, visible, |i| {
        members.row(rays.position[i] as usize)
    }))
}

#[cfg(feature = "parallel")]
fn run_jobs(
    jobs: &[CascadeJob],
    parallel: bool,
    run: &(dyn Fn(CascadeJob) -> HullSet + Sync),
) -> Vec<HullSet> {
    use rayon::prelude::*;
    if parallel && workers() > 1 {
        jobs.par_iter().map(|&job| run(job)).collect()
    } else {
        jobs.iter().map(|&job| run(job)).collect()
    }
}

#[cfg(not(feature = "parallel"))]
fn run_jobs(
    jobs: &[CascadeJob],
    _parallel: bool,
    run: &(dyn Fn(CascadeJob) -> HullSet + Sync),
) -> Vec<HullSet> {
    jobs.iter().map(|&job| run(job)).collect()
}
