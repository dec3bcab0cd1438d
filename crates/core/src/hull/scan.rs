//! What every build starts with: one pass over the input (finiteness, the range of the
//! coordinates, the axis extremes), the power-of-two prescaling that keeps the predicates exact,
//! and the first tetrahedron.

use super::{HullError, MAX_POINTS};
use crate::predicates::{above, collinear, Plane};
use glam::DVec3;
use std::cmp::Ordering;

/// One pass over the input: the first non-finite point (an error), the range of the absolute
/// values of the coordinates, and the points of smallest and largest x, y and z (first ones).
pub(super) struct Scan {
    max: f64,
    min_nonzero: f64,
    /// The first points of smallest and largest x, y and z: `[min x, max x, min y, ...]`.
    pub(super) extremes: [usize; 6],
    /// Smallest and largest coordinate on each axis.
    lo: DVec3,
    hi: DVec3,
}

/// The size check, the scan and the prescaling of `points`.
pub(super) fn prepare(points: &[DVec3]) -> Result<(Scan, Prescale), HullError> {
    prepare_scanned(points, || Scan::of(points))
}

/// [`prepare`] with the scan of `points` from `scan` ([`Scan::of`], or a [`ScanBlocks`] that
/// has seen them), called after the size check.
pub(super) fn prepare_scanned(
    points: &[DVec3],
    scan: impl FnOnce() -> Result<Scan, HullError>,
) -> Result<(Scan, Prescale), HullError> {
    if points.len() > MAX_POINTS {
        return Err(HullError::TooManyPoints { count: points.len() });
    }
    let scan = scan()?;
    let prescale = Prescale::for_range(scan.max, scan.min_nonzero)?;
    Ok((scan, prescale))
}

/// The scan of points that arrive block after block, so that a block is scanned while it is
/// still in cache from being written: blocks of [`ScanBlocks::BLOCK`] points in order, then
/// [`ScanBlocks::finish`] on all of them. [`Scan::of`] is this over a slice.
pub(crate) struct ScanBlocks {
    ext: [usize; 6],
    lo: DVec3,
    hi: DVec3,
    min_nonzero: DVec3,
    /// `c · 0` is 0 for a finite coordinate and NaN otherwise: one NaN makes the sum NaN.
    not_finite: DVec3,
    /// Points scanned so far.
    len: usize,
}

impl ScanBlocks {
    /// Points per block (any length for the last one).
    pub(crate) const BLOCK: usize = 32;

    pub(crate) fn new() -> Self {
        ScanBlocks {
            ext: [0; 6],
            lo: DVec3::INFINITY,
            hi: DVec3::NEG_INFINITY,
            min_nonzero: DVec3::INFINITY,
            not_finite: DVec3::ZERO,
            len: 0,
        }
    }

    /// Scans the next block: a branch-free pass for its box, and only when that reaches past
    /// the box so far (rare after the first blocks), a second look for the indices.
    #[inline]
    pub(crate) fn add(&mut self, block: &[DVec3]) {
        let Some(&first) = block.first() else {
            return;
        };
        let (mut blo, mut bhi) = (first, first);
        for &p in block {
            self.not_finite += p * 0.0;
            let a = p.abs();
            self.min_nonzero = self
                .min_nonzero
                .min(DVec3::select(a.cmpgt(DVec3::ZERO), a, DVec3::INFINITY));
            blo = blo.min(p);
            bhi = bhi.max(p);
        }
        if blo.cmplt(self.lo).any() || bhi.cmpgt(self.hi).any() {
            for (k, &p) in block.iter().enumerate() {
                for axis in 0..3 {
                    let c = p[axis];
                    if c < self.lo[axis] {
                        self.lo[axis] = c;
                        self.ext[2 * axis] = self.len + k;
                    }
                    if c > self.hi[axis] {
                        self.hi[axis] = c;
                        self.ext[2 * axis + 1] = self.len + k;
                    }
                }
            }
        }
        self.len += block.len();
    }

    /// The scan of `points`, every one of which went through [`ScanBlocks::add`] in order:
    /// [`HullError::NonFinite`] names the first non-finite point.
    pub(super) fn finish(self, points: &[DVec3]) -> Result<Scan, HullError> {
        debug_assert_eq!(self.len, points.len());
        if !self.not_finite.is_finite() {
            let index = points.iter().position(|p| !p.is_finite()).unwrap_or(0);
            return Err(HullError::NonFinite { index });
        }
        // No points: a zero box (the callers refuse fewer than four points).
        let (lo, hi) = if self.len == 0 {
            (DVec3::ZERO, DVec3::ZERO)
        } else {
            (self.lo, self.hi)
        };
        Ok(Scan {
            max: lo.abs().max(hi.abs()).max_element(),
            min_nonzero: self.min_nonzero.min_element(),
            extremes: self.ext,
            lo,
            hi,
        })
    }
}

impl Scan {
    /// The smallest and largest coordinate on each axis of the points multiplied by `prescale`.
    pub(super) fn bounds(&self, prescale: Prescale) -> (DVec3, DVec3) {
        (prescale.apply(self.lo), prescale.apply(self.hi))
    }

    /// [`ScanBlocks`] over `points`.
    pub(super) fn of(points: &[DVec3]) -> Result<Scan, HullError> {
        let mut blocks = ScanBlocks::new();
        for block in points.chunks(ScanBlocks::BLOCK) {
            blocks.add(block);
        }
        blocks.finish(points)
    }
}

/// Largest ratio, as a power of two, between the largest and the smallest nonzero absolute
/// coordinate for which the hull is exact.
const MAX_RANGE_LOG2: f64 = 500.0;

/// Smallest nonzero absolute coordinate used without prescaling (2^-200).
const MIN_UNSCALED: f64 = 6.223015277861142e-61;

/// The power of two the points are multiplied by before the hull is built (1 for most inputs),
/// as two factors applied one after the other, so that neither is subnormal or infinite.
/// Multiplying by a power of two is exact and keeps every orientation sign, so the hull of the
/// scaled points is the hull of the input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Prescale {
    first: f64,
    second: f64,
}

impl Prescale {
    /// No scaling.
    pub(super) const NONE: Prescale = Prescale {
        first: 1.0,
        second: 1.0,
    };

    /// Whether this is [`Prescale::NONE`].
    pub(super) fn is_identity(self) -> bool {
        self == Self::NONE
    }

    /// `p` prescaled.
    #[inline(always)]
    pub(super) fn apply(self, p: DVec3) -> DVec3 {
        p * self.first * self.second
    }

    /// The prescaling for coordinates whose magnitudes reach `max`, the smallest nonzero one
    /// being `min_nonzero`: a power of two that brings the largest coordinate to about 2^300
    /// when coordinates are so large or so small that the predicates' products would overflow
    /// or underflow (beyond 2^300, below 2^-200, or subnormal), else none. When no exact
    /// scaling can help, [`HullError::OutOfRange`]. When scaling would make some coordinate
    /// subnormal (and so round it), no scaling is done, or the input is refused as out of
    /// range.
    fn for_range(max: f64, min_nonzero: f64) -> Result<Self, HullError> {
        if max == 0.0 {
            return Ok(Self::NONE);
        }
        // The predicates are exact while products of three coordinate differences, and the
        // tails of their exact expansions (down to 2^-159 of a product), stay between 2^-1022
        // and 2^1023. With the largest coordinate at about 2^300 that holds when the smallest
        // nonzero one is at least 2^-200 (its differences are then at least 2^-252, or zero):
        // magnitudes within 2^500 of each other. A wider set has no exact answer here.
        if max.log2() - min_nonzero.log2() > MAX_RANGE_LOG2 {
            return Err(HullError::OutOfRange {
                min: min_nonzero,
                max,
            });
        }
        let e = max.log2().floor() as i32;
        let subnormal = min_nonzero < f64::MIN_POSITIVE;
        // Small coordinates (below 2^-200) beside large ones also lose exactness unscaled
        // (images from 2^-222 to 2^101 are not exact as they are; scaled by 2^199 they are).
        if (-200..=300).contains(&e) && !subnormal && min_nonzero >= MIN_UNSCALED {
            return Ok(Self::NONE);
        }
        // Bring the largest coordinate to about 2^300: products of three differences stay below
        // 2^1023, and small differences keep as much room above the underflow threshold as
        // possible. 2^(300-e) in two steps so that neither factor is subnormal or infinite.
        let shift = 300 - e;
        let first = 2f64.powi(shift / 2);
        let second = 2f64.powi(shift - shift / 2);
        let scaled_min = min_nonzero * first * second;
        if scaled_min < f64::MIN_POSITIVE {
            // Scaling would round small coordinates; unscaled, large ones overflow or small ones
            // underflow.
            if e > 340 || subnormal {
                return Err(HullError::OutOfRange {
                    min: min_nonzero,
                    max,
                });
            }
            return Ok(Self::NONE);
        }
        Ok(Prescale { first, second })
    }
}

/// The first tetrahedron of the hull of `points` (multiplied by `prescale`), whose axis
/// extremes are `extremes` (from [`Scan::of`]): [`tetrahedron_among_extremes`] when they span
/// one, else [`tetrahedron_among_all`].
pub(super) fn first_tetrahedron(
    points: &[DVec3],
    extremes: &[usize; 6],
    prescale: Prescale,
) -> Result<[u32; 4], HullError> {
    match tetrahedron_among_extremes(points, extremes, prescale) {
        Some(s) => Ok(s),
        None => tetrahedron_among_all(points, extremes, prescale),
    }
}

/// Four of the six axis extremes that span a tetrahedron exactly: the two farthest apart, the
/// one farthest from their line, the one farthest from their plane (of equally far ones, the
/// last in `extremes`), or `None` when those are flat.
fn tetrahedron_among_extremes(
    points: &[DVec3],
    extremes: &[usize; 6],
    prescale: Prescale,
) -> Option<[u32; 4]> {
    let p = extremes.map(|i| prescale.apply(points[i]));
    let at = |i: usize| p[i];
    let (a, b) = farthest_pair(&p);
    // All at distance zero: all equally far, so the last.
    let c = farthest_from_line(at, (0..6).rev(), p[a], p[b]).unwrap_or(5);
    if collinear(p[a], p[b], p[c]) {
        return None;
    }
    let d = farthest_from_plane(at, (0..6).rev(), &Plane::new(p[a], p[b], p[c])).unwrap_or(5);
    if above(p[a], p[b], p[c], p[d]) == Ordering::Equal {
        return None;
    }
    Some([a, b, c, d].map(|k| extremes[k] as u32))
}

/// Four points spanning a tetrahedron exactly, or why none exist: the two axis extremes
/// farthest apart, the point farthest from their line, the point farthest from their plane
/// (the first of equally far ones; the first point off the line or the plane when the farthest
/// is exactly on it).
pub(super) fn tetrahedron_among_all(
    points: &[DVec3],
    extremes: &[usize; 6],
    prescale: Prescale,
) -> Result<[u32; 4], HullError> {
    if points.is_empty() {
        return Err(HullError::TooFewPoints { distinct: 0 });
    }
    let at = |i: usize| prescale.apply(points[i]);
    let (a, b) = farthest_pair(&extremes.map(at));
    let (a, b) = (extremes[a], extremes[b]);
    let (pa, pb) = (at(a), at(b));
    if pa == pb {
        return Err(HullError::TooFewPoints { distinct: 1 });
    }
    let all = 0..points.len();
    let c = match farthest_from_line(at, all.clone(), pa, pb) {
        Some(c) if !collinear(pa, pb, at(c)) => c,
        _ => match all.clone().find(|&i| !collinear(pa, pb, at(i))) {
            Some(i) => i,
            None => return Err(not_spanning(points, HullError::Collinear)),
        },
    };
    let pc = at(c);
    let d = match farthest_from_plane(at, all.clone(), &Plane::new(pa, pb, pc)) {
        Some(d) if above(pa, pb, pc, at(d)) != Ordering::Equal => d,
        _ => match all.clone().find(|&i| above(pa, pb, pc, at(i)) != Ordering::Equal) {
            Some(i) => i,
            None => return Err(not_spanning(points, HullError::Coplanar)),
        },
    };
    Ok([a as u32, b as u32, c as u32, d as u32])
}

/// The two of `p` farthest apart (the first such pair).
fn farthest_pair(p: &[DVec3; 6]) -> (usize, usize) {
    let (mut a, mut b, mut best) = (0, 0, -1.0);
    for i in 0..6 {
        for j in 0..6 {
            let d = p[i].distance_squared(p[j]);
            if d > best {
                best = d;
                a = i;
                b = j;
            }
        }
    }
    (a, b)
}

/// The first index of `pool` with the largest positive `value`, or `None`.
fn farthest(pool: impl Iterator<Item = usize>, value: impl Fn(usize) -> f64) -> Option<usize> {
    let (mut found, mut best) = (None, 0.0);
    for i in pool {
        let v = value(i);
        if v > best {
            best = v;
            found = Some(i);
        }
    }
    found
}

/// Of `pool`, the point (`at(i)`) farthest from the line through `a` and `b` (rounded distances).
fn farthest_from_line(
    at: impl Fn(usize) -> DVec3,
    pool: impl Iterator<Item = usize>,
    a: DVec3,
    b: DVec3,
) -> Option<usize> {
    let ab = b - a;
    farthest(pool, |i| ab.cross(at(i) - a).length_squared())
}

/// Of `pool`, the point (`at(i)`) farthest from `plane` (rounded distances).
fn farthest_from_plane(
    at: impl Fn(usize) -> DVec3,
    pool: impl Iterator<Item = usize>,
    plane: &Plane,
) -> Option<usize> {
    farthest(pool, |i| plane.test(at(i)).value.abs())
}

/// The error for points that span no tetrahedron: [`HullError::TooFewPoints`] when fewer than 4
/// are distinct, else `flat` (collinear or coplanar).
fn not_spanning(points: &[DVec3], flat: HullError) -> HullError {
    let mut seen: Vec<DVec3> = Vec::with_capacity(4);
    for p in points {
        if !seen.contains(p) {
            seen.push(*p);
            if seen.len() >= 4 {
                return flat;
            }
        }
    }
    HullError::TooFewPoints { distinct: seen.len() }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blocks of any lengths give the scan of the whole slice: the same first extremes, box and
    /// range, and the first non-finite point.
    #[test]
    fn blocks_of_any_length_scan_as_the_whole() {
        let mut rng = crate::rng::SplitMix64(3);
        let mut pts: Vec<DVec3> = (0..1000)
            .map(|_| {
                DVec3::new(
                    rng.next_f64(),
                    rng.next_f64() - 0.5,
                    (rng.next_f64() * 8.0).floor(),
                )
            })
            .collect();
        let whole = Scan::of(&pts).unwrap();
        for lens in [[1, 32, 7], [32, 32, 32], [5, 100, 3]] {
            let mut blocks = ScanBlocks::new();
            let mut at = 0;
            for len in lens.iter().cycle() {
                let end = (at + len).min(pts.len());
                blocks.add(&pts[at..end]);
                at = end;
                if at == pts.len() {
                    break;
                }
            }
            let s = blocks.finish(&pts).unwrap();
            assert_eq!(s.extremes, whole.extremes, "{lens:?}");
            assert_eq!(
                (s.lo, s.hi, s.max, s.min_nonzero),
                (whole.lo, whole.hi, whole.max, whole.min_nonzero)
            );
        }
        // Ties on z (whole numbers): the first point of the smallest and largest is the extreme.
        let first_min_z = pts.iter().position(|p| p.z == whole.lo.z).unwrap();
        assert_eq!(whole.extremes[4], first_min_z);
        pts[617].y = f64::NAN;
        pts[800].x = f64::INFINITY;
        let mut blocks = ScanBlocks::new();
        for block in pts.chunks(13) {
            blocks.add(block);
        }
        assert!(matches!(
            blocks.finish(&pts),
            Err(HullError::NonFinite { index: 617 })
        ));
    }
}
