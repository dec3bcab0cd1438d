//! How densely the front surface samples the directions seen from the viewpoint: steps 1–3 of
//! the estimate in [`crate::gamma`] (cube map, solid angle, front layer), and the log-depth range.

use glam::DVec3;

/// Target mean number of points per occupied direction cell.
///
/// ```
/// use pitsil_core::gamma::POINTS_PER_CELL;
/// assert_eq!(POINTS_PER_CELL, 16.0);
/// ```
pub const POINTS_PER_CELL: f64 = 16.0;

/// A point is in its cell's front layer when its distance is within `1 + FRONT_SLOPE·h_θ` of the
/// cell's nearest point (`h_θ` the cell's angular size).
///
/// ```
/// use pitsil_core::{gamma::front_sampling, DVec3};
/// // Two parallel 100 x 100 sheets 0.5 apart, seen face-on: only the near one is front.
/// let pts: Vec<DVec3> = (0..20_000)
///     .map(|i| DVec3::new((i % 100) as f64 * 0.01, (i / 100 % 100) as f64 * 0.01, -0.5 * (i / 10_000) as f64))
///     .collect();
/// let s = front_sampling(&pts, DVec3::new(0.5, 0.5, 10.0)).unwrap();
/// assert!(s.front_points > 9_000 && s.front_points < 11_000, "{s:?}");
/// ```
pub const FRONT_SLOPE: f64 = 2.0;

/// The depth band, as fractions of the cloud's bounding-box diagonal, behind the surface in front
/// of a point in which [`FrontSampling::near_behind`] counts it.
///
/// ```
/// use pitsil_core::{gamma::front_sampling, DVec3};
/// // Two 100 x 100 sheets of side 1, 0.05 apart (3.5% of the diagonal): the far one is near
/// // behind. A single sheet seen at 70° from its normal has hardly anything behind it (cells
/// // along its edges, which miss a neighbour).
/// let sheets: Vec<DVec3> = (0..20_000)
///     .map(|i| DVec3::new((i % 100) as f64 * 0.01, (i / 100 % 100) as f64 * 0.01, -0.05 * (i / 10_000) as f64))
///     .collect();
/// let s = front_sampling(&sheets, DVec3::new(0.5, 0.5, 10.0)).unwrap();
/// assert!(s.near_behind > 0.4 && s.near_behind < 0.6, "{s:?}");
/// let grazing = front_sampling(&sheets[..10_000], DVec3::new(0.5, -9.0, 3.5)).unwrap();
/// assert!(grazing.near_behind < 0.05, "{grazing:?}");
/// ```
pub const NEAR_BEHIND: (f64, f64) = (0.02, 0.10);

/// Orthonormal frame whose third axis is `axis` (a unit vector).
fn frame(axis: DVec3) -> [DVec3; 3] {
    let helper = if axis.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
    let e1 = axis.cross(helper).normalize();
    let e2 = axis.cross(e1);
    [e1, e2, axis]
}

/// Cube-map coordinates of the direction `v` (any length > 0) in `frame`.
pub(super) fn cube_map(v: DVec3, f: &[DVec3; 3]) -> (u8, f64, f64) {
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
/// measurements [`auto_gamma`](super::auto_gamma) is computed from (steps 1–3 of the estimate in
/// [`crate::gamma`]'s documentation).
///
/// ```
/// use pitsil_core::{gamma::front_sampling, DVec3};
/// let pts: Vec<DVec3> = (0..10_000)
///     .map(|i| DVec3::new((i % 100) as f64 * 0.01, (i / 100) as f64 * 0.01, 0.0))
///     .collect();
/// let s = front_sampling(&pts, DVec3::new(0.5, 0.5, 10.0)).unwrap();
/// assert_eq!(s.points, 10_000);
/// assert!(s.depth_range > 0.0 && s.depth_range < 0.01, "{s:?}");
/// ```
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
    /// Fraction of the points lying [`NEAR_BEHIND`] behind the surface in front of them (the
    /// farthest of the nearest points of their direction cell and its eight neighbours, so that
    /// a surface seen at a grazing angle does not count as behind itself): the far sides of
    /// thin parts (arms, legs, walls) seen through their near sides.
    pub near_behind: f64,
}

impl FrontSampling {
    /// The front angular spacing `δ = √(Ω / n_f)` (radians).
    ///
    /// ```
    /// use pitsil_core::gamma::FrontSampling;
    /// let s = FrontSampling { solid_angle: 0.04, front_points: 10_000, points: 20_000, depth_range: 0.3, near_behind: 0.0 };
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
    sample_front(points, viewpoint, true)
}

/// [`front_sampling`], measuring [`FrontSampling::near_behind`] only when `near_behind` is set
/// (0 otherwise): the automatic γv does not read it.
pub(super) fn sample_front(points: &[DVec3], viewpoint: DVec3, near_behind: bool) -> Option<FrontSampling> {
    let cells = ViewCells::of(points, viewpoint)?;
    let mut sampling = cells.sampling;
    if near_behind {
        let behind = cells.near_behind_marks().iter().filter(|&&b| b).count();
        sampling.near_behind = behind as f64 / cells.dirs.len() as f64;
    }
    Some(sampling)
}

/// The directions of one view binned on the cube map: what [`FrontSampling`] is measured from,
/// and what the γ field ([`super::field`]) reads the near-behind points from.
pub(super) struct ViewCells {
    /// The cube map's frame: its third axis is the mean direction to the points.
    pub frame: [DVec3; 3],
    /// The usable points (finite, away from the viewpoint), in input order.
    pub dirs: Vec<Dir>,
    /// `(cell key, distance, index into dirs)`, sorted by key, then distance.
    order: Vec<(u64, f64, u32)>,
    /// `(key, nearest distance, first and past-the-end index into order)` of each occupied
    /// cell, by key.
    cells: Vec<(u64, f64, usize, usize)>,
    /// The bounding-box diagonal of the usable points.
    diagonal: f64,
    /// The measurements, with `near_behind` left at 0.
    pub sampling: FrontSampling,
}

/// One point in the cube-map frame: face, gnomonic coordinates and distance.
#[derive(Clone, Copy)]
pub(super) struct Dir {
    pub face: u8,
    pub x: f64,
    pub y: f64,
    pub r: f64,
}

impl ViewCells {
    /// The cells of `points` seen from `viewpoint`, `None` as for [`front_sampling`].
    pub fn of(points: &[DVec3], viewpoint: DVec3) -> Option<ViewCells> {
        if !viewpoint.is_finite() {
            return None;
        }
        // Relative vectors, their mean direction, and the bounding box of the points used.
        let mut mean = DVec3::ZERO;
        let mut count = 0usize;
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for &p in points {
            let v = p - viewpoint;
            let r = v.length();
            if r > 0.0 && r.is_finite() {
                mean += v / r;
                count += 1;
                lo = lo.min(p);
                hi = hi.max(p);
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

        // Initial cell size from the cone the cloud fills (solid angle 2π(1 − cos θmax)), refined
        // so that occupied cells hold POINTS_PER_CELL points on average.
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

        // Depth buffer per cell: sort by (cell, distance); the first point of a cell is its
        // nearest.
        let mut order: Vec<(u64, f64, u32)> = dirs
            .iter()
            .enumerate()
            .map(|(i, d)| (cell_key(d, h), d.r, i as u32))
            .collect();
        order.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut solid_angle = 0.0;
        let mut front = 0usize;
        let mut cells: Vec<(u64, f64, usize, usize)> = Vec::new();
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
            cells.push((key, order[start].1, start, end));
            start = end;
        }
        let sampling = FrontSampling {
            solid_angle,
            front_points: front,
            points: dirs.len(),
            depth_range: (r_max / r_min).ln(),
            near_behind: 0.0,
        };
        Some(ViewCells {
            frame: f,
            dirs,
            order,
            cells,
            diagonal: (hi - lo).length(),
            sampling,
        })
    }

    /// Whether each point of `dirs` lies [`NEAR_BEHIND`] behind the surface in front of it (see
    /// [`FrontSampling::near_behind`]).
    pub fn near_behind_marks(&self) -> Vec<bool> {
        let band = (NEAR_BEHIND.0 * self.diagonal, NEAR_BEHIND.1 * self.diagonal);
        let mut marks = vec![false; self.dirs.len()];
        for (&(.., start, end), surface) in self.cells.iter().zip(neighbour_surfaces(&self.cells)) {
            for e in &self.order[start..end] {
                marks[e.2 as usize] = e.1 - surface > band.0 && e.1 - surface < band.1;
            }
        }
        marks
    }
}

/// The surface in front of each cell of `cells` (sorted by key, as built by [`ViewCells::of`]):
/// the farthest nearest point of the cell and its eight neighbours (neighbours across cube faces
/// are not looked up).
///
/// The neighbours' keys differ from a cell's by ±1 (same row) and ±2^28 ± 1 (the rows beside):
/// the cell indices lie far from both ends of their 28 bits ([`cell_key`]), so no borrow or carry
/// crosses fields. The rows beside are found by two cursors that only move forward, since the
/// keys they look for grow with the cell's.
fn neighbour_surfaces(cells: &[(u64, f64, usize, usize)]) -> Vec<f64> {
    const ROW: u64 = 1 << 28;
    let (mut below, mut above) = (0usize, 0usize);
    let mut out = Vec::with_capacity(cells.len());
    for (c, &(key, nearest, ..)) in cells.iter().enumerate() {
        let mut surface = nearest;
        if c > 0 && cells[c - 1].0 == key - 1 {
            surface = surface.max(cells[c - 1].1);
        }
        if c + 1 < cells.len() && cells[c + 1].0 == key + 1 {
            surface = surface.max(cells[c + 1].1);
        }
        for (cursor, first) in [(&mut below, key - ROW - 1), (&mut above, key + ROW - 1)] {
            while *cursor < cells.len() && cells[*cursor].0 < first {
                *cursor += 1;
            }
            for &(k, r, ..) in &cells[*cursor..] {
                if k > first + 2 {
                    break;
                }
                surface = surface.max(r);
            }
        }
        out.push(surface);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The surfaces with every neighbour looked up by binary search.
    fn surfaces_by_search(cells: &[(u64, f64, usize, usize)]) -> Vec<f64> {
        cells
            .iter()
            .map(|&(key, nearest, ..)| {
                let mut surface = nearest;
                for di in [-1i64, 0, 1] {
                    for dj in [-1i64, 0, 1] {
                        let k = (key as i64 + di * (1 << 28) + dj) as u64;
                        if let Ok(c) = cells.binary_search_by_key(&k, |c| c.0) {
                            surface = surface.max(cells[c].1);
                        }
                    }
                }
                surface
            })
            .collect()
    }

    #[test]
    fn cursors_find_the_neighbours_a_search_finds() {
        // Points scattered over a 12 x 12 block of cells on two faces, some cells empty.
        let mut order: Vec<(u64, f64, u32)> = (0..5_000u64)
            .map(|i| {
                let u = |k| crate::rng::uniform(3, 4 * i + k);
                let (face, ci, cj) = ((u(0) * 2.0) as u64, (u(1) * 12.0) as u64, (u(2) * 12.0) as u64);
                let key = (face << 56) | ((ci + (1 << 27)) << 28) | (cj + (1 << 27));
                (key, 1.0 + u(3), i as u32)
            })
            .filter(|e| (e.0 & 7) != 3)
            .collect();
        order.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut cells = Vec::new();
        let mut start = 0;
        while start < order.len() {
            let end = start
                + order[start..]
                    .iter()
                    .take_while(|e| e.0 == order[start].0)
                    .count();
            cells.push((order[start].0, order[start].1, start, end));
            start = end;
        }
        let fast = neighbour_surfaces(&cells);
        assert_eq!(fast, surfaces_by_search(&cells));
        // The neighbours count: most surfaces lie behind their own cell's nearest point.
        let raised = fast.iter().zip(&cells).filter(|(s, c)| **s > c.1).count();
        assert!(raised > cells.len() / 2, "{raised} of {}", cells.len());
    }
}
