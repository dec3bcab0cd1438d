//! Randomized incremental insertion with point location by walking (no conflict lists).
//!
//! The points are inserted in a biased randomized insertion order (BRIO: rounds that grow
//! eightfold, each in the spatial order of the presort). A fixed point `c` strictly inside the
//! first tetrahedron stays strictly inside every later hull, so the hull is star-shaped around
//! it: the cones from `c` over the faces tile space. A new point `q` is located by walking from
//! the last face touched to the face whose cone holds `q` (exact signs of `q` against the planes
//! through `c` and each edge), then compared with that face's plane: strictly above, it is
//! inserted (the faces it sees are replaced by a cone to it); on or below, it lies in the
//! tetrahedron of `c` and that face, inside the hull, and is dropped for good.

use super::faces::{he_edge, he_face, Face, Surface, DEAD, NONE};
use super::{check_cancel, HullError, CANCEL_INTERVAL};
use crate::cancel::CancelToken;
use crate::predicates::{above, filter_bound, is_certain, Plane, PLANE_ERR};
use crate::rng::SplitMix64;
use glam::DVec3;
use std::cmp::Ordering;

/// The first round holds about this many points.
const FIRST_ROUND: usize = 128;

/// The incremental construction's scratch: the insertion order, kept for the next build of as
/// many points (the cascade builds several hulls of the same points in a row).
#[derive(Default)]
pub(super) struct Incremental {
    /// Every point, round after round.
    order: Vec<u32>,
    /// The rounds' boundaries in `order`.
    rounds: Vec<usize>,
    /// The point count and likely prefix `order` was made for.
    made_for: Option<(usize, usize)>,
}

impl Incremental {
    /// Inserts every point of `points` but the tetrahedron `s` (faces 0 to 3 of `surface`,
    /// already built) in BRIO order; the first `likely` points form the rounds, the rest
    /// follows (0: all points form the rounds). `bounds`: the smallest and largest coordinate
    /// of the points on each axis. Returns `Ok(false)` when no interior point could be fixed
    /// (the caller then uses quickhull).
    pub(super) fn insert_all(
        &mut self,
        surface: &mut Surface,
        points: &[DVec3],
        s: [u32; 4],
        bounds: (DVec3, DVec3),
        likely: usize,
        cancel: Option<&CancelToken>,
    ) -> Result<bool, HullError> {
        let [a, b, c, d] = s.map(|i| points[i as usize]);
        let centre = ((a + b) + (c + d)) * 0.25;
        if (0..4).any(|f| surface.side(points, f, centre) != Ordering::Less) {
            return Ok(false);
        }
        let walk = Walk::new(bounds, centre);
        self.brio_order(points.len(), likely);
        let mut last = 0u32;
        // A fixed seed: every build of the same points is the same.
        let mut coins = Coins::new(0);
        for w in self.rounds.windows(2) {
            for batch in self.order[w[0]..w[1]].chunks(CANCEL_INTERVAL) {
                check_cancel(cancel)?;
                for &p in batch {
                    if s.contains(&p) {
                        // A corner of the first tetrahedron, already on the surface.
                        continue;
                    }
                    let q = points[p as usize];
                    let f = locate(&surface.faces, points, &walk, q, last, &mut coins)?;
                    match surface.side(points, f, q) {
                        Ordering::Greater => {
                            surface.find_visible(points, f, q);
                            surface.build_cone(points, p)?;
                            last = surface.cone[0];
                        }
                        Ordering::Equal => {
                            surface.candidates.push(p);
                            last = f;
                        }
                        Ordering::Less => last = f,
                    }
                }
            }
        }
        Ok(true)
    }

    /// Takes `buffer`'s memory for the next insertion order (its contents are not used).
    pub(super) fn reuse(&mut self, buffer: Vec<u32>) {
        self.order = buffer;
        self.made_for = None;
    }

    /// `self.order`: every index below `n`, in rounds that grow eightfold (the last round
    /// holds seven eighths of the points, the one before seven eighths of the rest, and so on; a
    /// point's round comes from a hash of its index), each round in index order (the presort's
    /// spatial order); `self.rounds`: the rounds' boundaries in it. With a prefix of `likely`
    /// vertices, the rounds cover the prefix and the rest of the points follow as one more
    /// round. Kept as it is when it was made for the same `n` and `likely`.
    fn brio_order(&mut self, n: usize, likely: usize) {
        let likely = likely.min(n);
        if self.made_for == Some((n, likely)) {
            return;
        }
        let m = if likely > 0 { likely } else { n };
        let mut brio_rounds = 1usize;
        while FIRST_ROUND << (3 * brio_rounds) <= m {
            brio_rounds += 1;
        }
        let rounds = brio_rounds + usize::from(likely > 0);
        // Rounds counted from the last: k with probability (7/8)·(1/8)^k, from triples of ones
        // at the bottom of the hash.
        let round_of = |i: u32| -> usize {
            if likely > 0 && i as usize >= likely {
                return brio_rounds;
            }
            let k = (crate::rng::mix64(u64::from(i)).trailing_ones() / 3) as usize;
            brio_rounds - 1 - k.min(brio_rounds - 1)
        };
        self.rounds.clear();
        self.rounds.resize(rounds + 1, 0);
        let starts = &mut self.rounds;
        for i in 0..n as u32 {
            starts[round_of(i) + 1] += 1;
        }
        for r in 0..rounds {
            starts[r + 1] += starts[r];
        }
        self.order.clear();
        self.order.resize(n, NONE);
        for i in 0..n as u32 {
            let slot = &mut starts[round_of(i)];
            self.order[*slot] = i;
            *slot += 1;
        }
        // Now starts[r] is the end of round r: shifted one place up, the boundaries.
        starts.rotate_right(1);
        starts[0] = 0;
        self.made_for = Some((n, likely));
    }
}

/// A face whose closed cone from `centre` holds `q`, found by a stochastic visibility walk
/// from face `start` (alive); an exhaustive search if the walk is unexpectedly long.
///
/// Edge `x -> y` is crossed when `q` is strictly beyond the plane `(c, x, y)`, the sign of
/// `((x − c)×(y − c))·(q − c) = (x − c)·((y − c)×w)` with `w = q − c`. The walk keeps, for
/// the two corners of the edge it came in by, the difference `x − c` and its product with
/// `w`, so a step computes them for the face's third corner only, and each edge test is
/// one dot product (see [`Walk`] for its bound).
fn locate(
    faces: &[Face],
    points: &[DVec3],
    walk: &Walk,
    q: DVec3,
    start: u32,
    coins: &mut Coins,
) -> Result<u32, HullError> {
    const NEXT: [usize; 5] = [1, 2, 0, 1, 2];
    let centre = walk.centre;
    let (w, bound) = walk.prepare(q);
    // Is `q` strictly beyond the plane through `centre`, `x` and `y` (`dx = x − c`,
    // `gy = (y − c)×w`)?
    let outside = |dx: DVec3, gy: DVec3, x: u32, y: u32| walk.outside(dx, gy, bound, points, [x, y], q);
    // The start face: its three edges from a random one, `x -> y` as `(i, NEXT[i])`.
    let face = &faces[start as usize];
    let v = face.v;
    let rel = |k: usize| points[v[k] as usize] - centre;
    let i0 = ((coins.take(8) * 3) >> 8) as usize;
    let (i1, i2) = (NEXT[i0], NEXT[i0 + 1]);
    let (d0, d1) = (rel(i0), rel(i1));
    let g1 = d1.cross(w);
    // The edge crossed, with what the next face needs of its ends (see below).
    let (i, ga, db) = if outside(d0, g1, v[i0], v[i1]) {
        (i0, g1, d0)
    } else {
        let d2 = rel(i2);
        let g2 = d2.cross(w);
        if outside(d1, g2, v[i1], v[i2]) {
            (i1, g2, d1)
        } else {
            let g0 = d0.cross(w);
            if outside(d2, g0, v[i2], v[i0]) {
                (i2, g0, d2)
            } else {
                return Ok(start);
            }
        }
    };
    // Across edge `x -> y` the next face has `y -> x` as edge `e`: its corner `e` is `y`
    // (called A below), `e + 1` is `x` (B), and `e + 2` is new (C). Of A only `(a − c)×w`
    // is needed, of B only `b − c`.
    let t = face.twin[i];
    let (mut f, mut e) = (he_face(t), he_edge(t));
    let (mut ia, mut ga) = (v[NEXT[i]], ga);
    let (mut ib, mut db) = (v[i], db);
    let limit = 64 + faces.len();
    let mut steps = 1usize;
    loop {
        let face = &faces[f as usize];
        let ic = face.v[NEXT[e + 1]];
        let dc = points[ic as usize] - centre;
        let gc = dc.cross(w);
        // Edges B -> C (e + 1) and C -> A (e + 2): both tests (a dot product each), and a
        // random one of them when both would do (chosen without a branch: a coin toss
        // would be mispredicted every other time).
        let (bc, ca) = (outside(db, gc, ib, ic), outside(dc, ga, ic, ia));
        let bc = bc & (!ca | (coins.take(1) == 0));
        let t = if bc {
            // The next face enters by C -> B: A is C, B stays.
            (ia, ga) = (ic, gc);
            face.twin[NEXT[e]]
        } else if ca {
            // By A -> C: A stays, B is C.
            (ib, db) = (ic, dc);
            face.twin[NEXT[e + 1]]
        } else {
            return Ok(f);
        };
        f = he_face(t);
        e = he_edge(t);
        steps += 1;
        if steps > limit {
            return locate_exhaustively(faces, points, centre, q);
        }
    }
}

/// The first live face whose closed cone from `centre` holds `q` (the cones tile space).
fn locate_exhaustively(faces: &[Face], points: &[DVec3], centre: DVec3, q: DVec3) -> Result<u32, HullError> {
    for (f, face) in faces.iter().enumerate() {
        if face.mark == DEAD {
            continue;
        }
        let inside = (0..3).all(|i| {
            let a = points[face.v[i] as usize];
            let b = points[face.v[(i + 1) % 3] as usize];
            !outside_edge(centre, a, b, q)
        });
        if inside {
            return Ok(f as u32);
        }
    }
    // The cones from an interior point cover space: this would be a bug.
    Err(HullError::Internal("no face's cone holds a point".into()))
}

/// The walk's random bits: 64 from each SplitMix64 draw.
struct Coins {
    rng: SplitMix64,
    bits: u64,
    left: u32,
}

impl Coins {
    fn new(seed: u64) -> Self {
        Coins {
            rng: SplitMix64(seed),
            bits: 0,
            left: 0,
        }
    }

    /// The next `k` random bits (`k` below 64), as the low bits of the result.
    #[inline(always)]
    fn take(&mut self, k: u32) -> u64 {
        if self.left < k {
            self.bits = self.rng.next_u64();
            self.left = 64;
        }
        let out = self.bits & ((1u64 << k) - 1);
        self.bits >>= k;
        self.left -= k;
        out
    }
}

/// What the walks share: the centre, and one error scale of the edge test valid for every
/// plane through the centre and two of the points.
///
/// The walk evaluates `u·(v×w)` for `u = a−c`, `v = b−c`, `w = q−c` (each difference rounded),
/// which is `((a−c)×(b−c))·(q−c)`. Its error is at most `8ε·P + O(ε²)` with
/// `P = Σ_i |u_i|(|v_j||w_k| + |v_k||w_j|)`: `3ε` from the rounded differences, `2ε` from the
/// cross product, `3ε` from the dot product, the count behind [`Plane`]'s `10ε`. With `M` the
/// largest `|p−c|∞` over all points (the same rounded differences), `P ≤ 2M²·|w|₁`, so one
/// scale `PLANE_ERR·2M²` serves every edge. Coordinates within the prescaled range keep every
/// nonzero product of three differences far above the underflow threshold; when `M` is below
/// 2^-500 (never after the prescaling of tiny inputs) the scale is 0 and every test takes the
/// per-edge filter.
struct Walk {
    centre: DVec3,
    err: f64,
}

impl Walk {
    /// `bounds`: the smallest and largest coordinate of the points on each axis. `M` comes from
    /// them: `fl(p − c)` is monotone in `p`, so its largest magnitude is at an extreme.
    fn new(bounds: (DVec3, DVec3), centre: DVec3) -> Self {
        let (lo, hi) = bounds;
        let m = (lo - centre).abs().max((hi - centre).abs()).max_element();
        let err = if m >= 2f64.powi(-500) {
            PLANE_ERR * 2.0 * m * m * (1.0 + 8.0 * f64::EPSILON)
        } else {
            0.0
        };
        Walk { centre, err }
    }

    /// `q − centre` and the filter bound for `q` against any edge plane (0: none holds).
    #[inline(always)]
    fn prepare(&self, q: DVec3) -> (DVec3, f64) {
        let w = q - self.centre;
        let bound = filter_bound(self.err, w) * (1.0 + 8.0 * f64::EPSILON);
        (w, bound)
    }

    /// [`outside_edge`] for the corners `[x, y]` (indices into `points`), through the shared
    /// bound first: `dx = x − c`, `gy = (y − c)×w`, `(w, bound)` from [`Walk::prepare`].
    #[inline(always)]
    fn outside(&self, dx: DVec3, gy: DVec3, bound: f64, points: &[DVec3], ends: [u32; 2], q: DVec3) -> bool {
        let value = dx.dot(gy);
        if is_certain(value, bound) {
            value < 0.0
        } else {
            outside_edge(self.centre, points[ends[0] as usize], points[ends[1] as usize], q)
        }
    }
}

/// Is `q` strictly on the far side (from the face) of the plane through `centre`, `a`, `b`?
/// For a face `(a, b, d)` counter-clockwise from outside and `centre` inside, `d` is above
/// `(centre, a, b)`.
#[inline(always)]
fn outside_edge(centre: DVec3, a: DVec3, b: DVec3, q: DVec3) -> bool {
    match Plane::new(centre, a, b).test(q).certain {
        Some(s) => s == Ordering::Less,
        None => above(centre, a, b, q) == Ordering::Less,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shared-bound edge test agrees with the exact predicate on near-degenerate inputs:
    /// thin shells, points nudged by a few ulps off edge planes, and wide coordinate ranges.
    #[test]
    fn shared_bound_edge_test_matches_exact() {
        let mut g = 99u64;
        let mut f = || {
            g = crate::rng::mix64(g);
            (g >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut decided_fast = 0usize;
        for case in 0..200_000u32 {
            let scale = 2f64.powi((case % 13) as i32 * 40 - 240);
            let mut pt = || {
                let v = DVec3::new(f() - 0.5, f() - 0.5, f() - 0.5).normalize_or_zero();
                v * (1.0 - 1e-5 * f()) * scale
            };
            let pts: Vec<DVec3> = (0..8).map(|_| pt()).collect();
            let centre = DVec3::new(f() - 0.5, f() - 0.5, f() - 0.5) * 0.1 * scale;
            let lo = pts.iter().fold(pts[0], |m, &p| m.min(p));
            let hi = pts.iter().fold(pts[0], |m, &p| m.max(p));
            let walk = Walk::new((lo, hi), centre);
            let (a, b) = (pts[0], pts[1]);
            let mut q = pts[2];
            if case % 3 == 0 {
                // Onto the edge plane, then a few ulps off it.
                let t = f();
                q = centre + ((a - centre) * t + (b - centre) * (1.0 - t)) * 1.3;
                q.x += q.x * f64::EPSILON * (f() - 0.5) * 8.0;
            }
            let (w, bound) = walk.prepare(q);
            let (du, gv) = (a - centre, (b - centre).cross(w));
            let fast = walk.outside(du, gv, bound, &[a, b], [0, 1], q);
            assert_eq!(
                fast,
                above(centre, a, b, q) == Ordering::Less,
                "{centre:?} {a:?} {b:?} {q:?}"
            );
            if is_certain(du.dot(gv), bound) {
                decided_fast += 1;
            }
        }
        assert!(
            decided_fast > 100_000,
            "the shared bound decided only {decided_fast}"
        );
    }
}
