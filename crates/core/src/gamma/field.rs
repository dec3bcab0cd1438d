//! The automatic γv varied over the directions of a view on a noisy cloud ([`GammaField`]): the
//! noise weakening is withdrawn in the directions where thin parts are seen ([`crate::gamma`],
//! "Noise: γv and its field").

use super::front::ViewCells;
use super::noise_weakening;
use crate::inversion::LogPolar;
use crate::noise::NoiseScale;
use glam::DVec3;

/// The local near-behind fractions across which the noise weakening of γv is withdrawn: all of
/// it stays in directions where at most the first fraction of the points lies near behind the
/// surface in front of them, none where at least the second does.
///
/// ```
/// use pitsil_core::gamma::THIN_GATE;
/// assert!(THIN_GATE.0 < THIN_GATE.1);
/// ```
pub const THIN_GATE: (f64, f64) = (0.15, 0.25);

/// The coarse direction cells of a [`GammaField`] across the widest extent of the view on a
/// cube face (in gnomonic coordinates).
///
/// ```
/// use pitsil_core::gamma::FIELD_CELLS_ACROSS;
/// assert_eq!(FIELD_CELLS_ACROSS, 16);
/// ```
pub const FIELD_CELLS_ACROSS: usize = 16;

/// A factor on γv that varies smoothly over the directions seen from a viewpoint, and the hull
/// input that applies it.
///
/// The automatic γv of a noisy cloud is weakened by `w` ([`noise_weakening`]) for the noise dips,
/// but the weakening lets the far sides of thin parts leak through their near sides. The field
/// gives each direction `θ` the factor `m(θ) = w / (1 + (w − 1)·g(b(θ)))`, from 1 (all of the
/// weakening) to `w` (none of it), `g` falling from 1 to 0 as the local near-behind fraction
/// `b(θ)` rises through [`THIN_GATE`]. `b` is the fraction of the points lying
/// [`NEAR_BEHIND`](super::NEAR_BEHIND) behind the surface in front of them
/// ([`FrontSampling::near_behind`](super::FrontSampling::near_behind), counted per coarse cell
/// of the cube map, [`FIELD_CELLS_ACROSS`] across the view), averaged over each cell and its
/// eight neighbours and interpolated bilinearly between cell centres.
///
/// The visibility hull then reads `m(θ)·(ln r − ln r_ref)` in place of `ln r`
/// ([`GammaField::log_distance`]): its images are `u·r_ref^{−γ m}·r^{γ m}`, the exponential
/// inversion with `γ·m(θ)`, rescaled along each ray so that a point at the median distance
/// `r_ref` keeps its image whatever the factor. With a factor that changes little between
/// neighbouring directions the hull is locally that of the exponent `γ·m`.
///
/// ```
/// use pitsil_core::{gamma::GammaField, noise::NoiseScale, DVec3};
/// // A 1 x 1 sheet of 20k points seen face-on, and a second one 0.05 behind its left half.
/// let pts: Vec<DVec3> = (0..30_000)
///     .map(|i| {
///         let (x, y) = ((i % 200) as f64 / 200.0, (i / 200 % 100) as f64 / 100.0);
///         if i < 20_000 { DVec3::new(x, y, 0.0) } else { DVec3::new(x / 2.0, y, -0.05) }
///     })
///     .collect();
/// let eye = DVec3::new(0.5, 0.5, 10.0);
/// let noisy = NoiseScale { ratio: 0.2, coarse_ratio: 0.05 };
/// let field = GammaField::of(&pts, eye, &noisy).unwrap();
/// // Over the left half the weakening (1.4) is withdrawn, over the right half it stays.
/// let at = |x: f64| field.factor(DVec3::new(x, 0.5, 0.0) - eye);
/// assert!((at(0.2) - 1.4).abs() < 1e-9, "{}", at(0.2));
/// assert_eq!(at(0.85), 1.0);
/// // A clean cloud has no weakening, and no field.
/// assert_eq!(GammaField::of(&pts, eye, &NoiseScale::default()), None);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct GammaField {
    /// The frame of the cube map the cells lie on.
    frame: [DVec3; 3],
    /// One grid per cube face the view covers.
    faces: Vec<FaceGrid>,
    /// The noise weakening `w` the field withdraws.
    weakening: f64,
    /// `ln r_ref`: the median log-distance of the points.
    ln_ref: f64,
}

/// The coarse cells of one cube face: the smoothed near-behind fraction at each cell centre.
#[derive(Clone, Debug, PartialEq)]
struct FaceGrid {
    face: u8,
    /// Gnomonic coordinates of the grid's corner.
    lo: (f64, f64),
    /// Cell side (gnomonic).
    side: f64,
    /// Cells along x and y.
    size: (usize, usize),
    /// The near-behind fraction of each cell and its neighbours, row by row (y major).
    behind: Vec<f64>,
}

impl FaceGrid {
    /// The bilinear interpolation of `behind` at `(x, y)`, clamped to the cell centres.
    fn behind_at(&self, x: f64, y: f64) -> f64 {
        let (nx, ny) = self.size;
        let a = ((x - self.lo.0) / self.side - 0.5).clamp(0.0, (nx - 1) as f64);
        let b = ((y - self.lo.1) / self.side - 0.5).clamp(0.0, (ny - 1) as f64);
        let (x0, y0) = (a.floor() as usize, b.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(nx - 1), (y0 + 1).min(ny - 1));
        let (fx, fy) = (a - x0 as f64, b - y0 as f64);
        let v = |i: usize, j: usize| self.behind[j * nx + i];
        let low = v(x0, y0) * (1.0 - fx) + v(x1, y0) * fx;
        let high = v(x0, y1) * (1.0 - fx) + v(x1, y1) * fx;
        low * (1.0 - fy) + high * fy
    }
}

impl GammaField {
    /// The field of `points` seen from `viewpoint` on a cloud with `noise`: `None` when the
    /// automatic γv has no noise weakening to withdraw (a clean cloud) or fewer than 4 points are
    /// usable (see [`front_sampling`](super::front_sampling)).
    ///
    /// ```
    /// use pitsil_core::{gamma::GammaField, noise::NoiseScale, DVec3};
    /// let noisy = NoiseScale { ratio: 0.2, coarse_ratio: 0.05 };
    /// assert_eq!(GammaField::of(&[DVec3::X, DVec3::Y], DVec3::ZERO, &noisy), None);
    /// ```
    pub fn of(points: &[DVec3], viewpoint: DVec3, noise: &NoiseScale) -> Option<GammaField> {
        let weakening = noise_weakening(noise);
        if weakening <= 1.0 {
            return None;
        }
        Self::of_cells(&ViewCells::of(points, viewpoint)?, weakening)
    }

    /// The field of a view's cells for the noise weakening `weakening` (> 1).
    pub(super) fn of_cells(cells: &ViewCells, weakening: f64) -> Option<GammaField> {
        let marks = cells.near_behind_marks();
        // Each face's extent; the cell side is set by the widest.
        let mut extent = [(f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY); 6];
        for d in &cells.dirs {
            let e = &mut extent[d.face as usize];
            *e = (e.0.min(d.x), e.1.min(d.y), e.2.max(d.x), e.3.max(d.y));
        }
        let span = extent
            .iter()
            .filter(|e| e.0 <= e.2)
            .map(|e| (e.2 - e.0).max(e.3 - e.1))
            .fold(0f64, f64::max);
        let side = span * 1.0001 / FIELD_CELLS_ACROSS as f64;
        if !(side > 0.0 && side.is_finite()) {
            return None;
        }
        let mut faces: Vec<FaceGrid> = Vec::new();
        let mut slot = [usize::MAX; 6];
        for (face, e) in extent.iter().enumerate().filter(|(_, e)| e.0 <= e.2) {
            let cells_along = |lo: f64, hi: f64| (((hi - lo) / side) as usize + 1).min(FIELD_CELLS_ACROSS);
            let size = (cells_along(e.0, e.2), cells_along(e.1, e.3));
            slot[face] = faces.len();
            faces.push(FaceGrid {
                face: face as u8,
                lo: (e.0, e.1),
                side,
                size,
                behind: vec![0.0; size.0 * size.1],
            });
        }
        // Counts per cell: all points, and those near behind.
        let mut counts: Vec<Vec<(f64, f64)>> =
            faces.iter().map(|g| vec![(0.0, 0.0); g.behind.len()]).collect();
        for (d, &behind) in cells.dirs.iter().zip(&marks) {
            let f = slot[d.face as usize];
            let g = &faces[f];
            let i = (((d.x - g.lo.0) / side) as usize).min(g.size.0 - 1);
            let j = (((d.y - g.lo.1) / side) as usize).min(g.size.1 - 1);
            let c = &mut counts[f][j * g.size.0 + i];
            c.0 += 1.0;
            c.1 += behind as u8 as f64;
        }
        // The fraction over each cell and its eight neighbours.
        for (g, counts) in faces.iter_mut().zip(&counts) {
            let (nx, ny) = g.size;
            for j in 0..ny {
                for i in 0..nx {
                    let (mut all, mut behind) = (0.0, 0.0);
                    for jj in j.saturating_sub(1)..(j + 2).min(ny) {
                        for ii in i.saturating_sub(1)..(i + 2).min(nx) {
                            all += counts[jj * nx + ii].0;
                            behind += counts[jj * nx + ii].1;
                        }
                    }
                    g.behind[j * nx + i] = if all > 0.0 { behind / all } else { 0.0 };
                }
            }
        }
        let mut ln_r: Vec<f64> = cells.dirs.iter().map(|d| d.r.ln()).collect();
        let mid = ln_r.len() / 2;
        let ln_ref = *ln_r.select_nth_unstable_by(mid, f64::total_cmp).1;
        Some(GammaField {
            frame: cells.frame,
            faces,
            weakening,
            ln_ref,
        })
    }

    /// The factor `m` on γv in the direction `dir` (any length; 1 for the zero vector and for
    /// directions on a cube face the view does not cover).
    ///
    /// ```
    /// use pitsil_core::{gamma::GammaField, noise::NoiseScale, DVec3};
    /// let pts: Vec<DVec3> = (0..4_000).map(|i| DVec3::new((i % 64) as f64, (i / 64) as f64, 0.0)).collect();
    /// let field = GammaField::of(&pts, DVec3::new(32.0, 32.0, 100.0), &NoiseScale { ratio: 0.2, coarse_ratio: 0.05 }).unwrap();
    /// // One sheet: nothing lies behind it, and the weakening stays everywhere.
    /// assert_eq!(field.factor(DVec3::new(0.0, 0.0, -1.0)), 1.0);
    /// assert_eq!(field.factor(DVec3::ZERO), 1.0);
    /// ```
    pub fn factor(&self, dir: DVec3) -> f64 {
        if dir == DVec3::ZERO || !dir.is_finite() {
            return 1.0;
        }
        let (face, x, y) = super::front::cube_map(dir, &self.frame);
        let Some(g) = self.faces.iter().find(|g| g.face == face) else {
            return 1.0;
        };
        let (lo, hi) = THIN_GATE;
        let open = ((hi - g.behind_at(x, y)) / (hi - lo)).clamp(0.0, 1.0);
        self.weakening / (1.0 + (self.weakening - 1.0) * open)
    }

    /// What the visibility hull reads in place of a ray's `ln r`: `m(u)·(ln r − ln r_ref)`, so
    /// that [`LogPolar::image`] with γv gives the field's image (zero for the centre's ray).
    ///
    /// ```
    /// use pitsil_core::{gamma::GammaField, inversion::LogPolar, noise::NoiseScale, DVec3};
    /// let pts: Vec<DVec3> = (0..4_000).map(|i| DVec3::new((i % 64) as f64, (i / 64) as f64, 0.0)).collect();
    /// let eye = DVec3::new(32.0, 32.0, 100.0);
    /// let field = GammaField::of(&pts, eye, &NoiseScale { ratio: 0.2, coarse_ratio: 0.05 }).unwrap();
    /// // A factor of 1 everywhere: a constant shift, which scales every image alike.
    /// let (a, b) = (LogPolar::of(pts[0], eye), LogPolar::of(pts[100], eye));
    /// let shift = a.ln_r - field.log_distance(a);
    /// assert!((b.ln_r - field.log_distance(b) - shift).abs() < 1e-12);
    /// assert_eq!(field.log_distance(LogPolar::default()), 0.0);
    /// ```
    pub fn log_distance(&self, ray: LogPolar) -> f64 {
        if ray.dir == DVec3::ZERO {
            return 0.0;
        }
        self.factor(ray.dir) * (ray.ln_r - self.ln_ref)
    }

    /// Puts [`GammaField::log_distance`] in place of every ray's `ln r`.
    ///
    /// ```
    /// use pitsil_core::{gamma::GammaField, inversion::LogPolar, noise::NoiseScale, DVec3};
    /// let pts: Vec<DVec3> = (0..4_000).map(|i| DVec3::new((i % 64) as f64, (i / 64) as f64, 0.0)).collect();
    /// let eye = DVec3::new(32.0, 32.0, 100.0);
    /// let field = GammaField::of(&pts, eye, &NoiseScale { ratio: 0.2, coarse_ratio: 0.05 }).unwrap();
    /// let rays: Vec<LogPolar> = pts.iter().map(|&p| LogPolar::of(p, eye)).collect();
    /// let mut applied = rays.clone();
    /// field.apply(&mut applied);
    /// assert_eq!(applied[7].dir, rays[7].dir);
    /// assert_eq!(applied[7].ln_r, field.log_distance(rays[7]));
    /// ```
    pub fn apply(&self, rays: &mut [LogPolar]) {
        for r in rays {
            r.ln_r = self.log_distance(*r);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::operators::OperatorContext;

    /// Two noisy 1 x 1 sheets 0.05 apart (a slab), 20k points each, seen face-on from `eye`,
    /// with the near sheet's points first.
    fn slab(seed: u64) -> Vec<DVec3> {
        let mut r = crate::rng::SplitMix64(seed);
        let mut normal = || {
            let (u1, u2) = (r.next_f64(), r.next_f64());
            (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        };
        (0..40_000)
            .map(|i| {
                let (x, y) = (crate::rng::uniform(9, 2 * i), crate::rng::uniform(9, 2 * i + 1));
                DVec3::new(x, y, -0.05 * (i / 20_000) as f64 + 0.0014 * normal())
            })
            .collect()
    }

    #[test]
    fn the_field_withdraws_the_weakening_behind_thin_parts_only() {
        // A slab over the left half of a single sheet: the far sheet of the slab is near behind.
        let sheet = slab(5);
        let pts: Vec<DVec3> = sheet
            .iter()
            .enumerate()
            .filter(|&(i, p)| i < 20_000 || p.x < 0.5)
            .map(|(_, &p)| p)
            .collect();
        let eye = DVec3::new(0.5, 0.5, 10.0);
        let noise = NoiseScale::of(&pts);
        assert!(noise_weakening(&noise) > 1.3, "{noise:?}");
        let field = GammaField::of(&pts, eye, &noise).unwrap();
        let w = noise_weakening(&noise);
        for y in [0.2, 0.5, 0.8] {
            let (slab, single) = (
                field.factor(DVec3::new(0.2, y, 0.0) - eye),
                field.factor(DVec3::new(0.8, y, 0.0) - eye),
            );
            assert!((slab - w).abs() < 1e-9, "{slab} at y {y}");
            assert_eq!(single, 1.0, "at y {y}");
        }
        // With the field, the visibility hull keeps far fewer of the far sheet's points than
        // with γv alone, and as many of the near sheet's.
        let gamma = super::super::auto_gamma_with(&pts, eye, &noise);
        let rays: Vec<LogPolar> = pts.iter().map(|&p| LogPolar::of(p, eye)).collect();
        let mut with_field = rays.clone();
        field.apply(&mut with_field);
        let mut ctx = OperatorContext::new();
        let mut count = |rays: &[LogPolar]| {
            let set = ctx.hull_of_log_polar(rays, gamma, None).unwrap();
            let far = set.iter().filter(|&&k| k >= 20_000).count();
            (set.len() - far, far)
        };
        let (near_plain, far_plain) = count(&rays);
        let (near_field, far_field) = count(&with_field);
        // The hull that applies the field as it reads each ray keeps the same set, on a field
        // that varies (1 over the single sheet, w over the slab).
        let mut applied = ctx.hull_of_log_polar(&with_field, gamma, None).unwrap();
        let mut varied = ctx.hull_of_log_polar_varied(&rays, gamma, &field).unwrap();
        applied.sort_unstable();
        varied.sort_unstable();
        assert_eq!(varied, applied);
        assert!(
            far_field * 2 < far_plain,
            "far sheet: {far_field} with the field, {far_plain} without"
        );
        assert!(
            near_field as f64 > 0.97 * near_plain as f64,
            "near sheet: {near_field} against {near_plain}"
        );
    }
}
