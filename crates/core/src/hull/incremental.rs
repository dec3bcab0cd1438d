//! Randomized incremental insertion with point location by walking (no conflict lists).
//!
//! The points are inserted in a biased randomized insertion order (BRIO: rounds of doubling
//! size, each in the spatial order of the presort). A fixed point `c` strictly inside the first
//! tetrahedron stays strictly inside every later hull, so the hull is star-shaped around it:
//! the cones from `c` over the faces tile space. A new point `q` is located by walking from
//! the last face touched to the face whose cone holds `q` (exact signs of `q` against the planes
//! through `c` and each edge), then compared with that face's plane: strictly above, it is
//! inserted (the faces it sees are replaced by a cone to it); on or below, it lies in the
//! tetrahedron of `c` and that face, inside the hull, and is dropped for good.

use super::{
    he_edge, he_face, initial_simplex, radix_sort, simplex_among_extremes, HullBuilder, HullError, NONE,
};
use crate::predicates::{above, Plane, PLANE_ERR, TINY};
use glam::DVec3;
use std::cmp::Ordering;

/// The first round holds about this many points.
const FIRST_ROUND: usize = 128;

impl HullBuilder {
    /// `self.perm`: the input indices in the order of a 2D Hilbert curve over the points'
    /// directions from the centre of the first tetrahedron (octahedral map, 12 bits per axis);
    /// the walks happen on exactly these directions. Returns the first tetrahedron in sorted
    /// places (`scale_by` is the prescaling the hull will work with).
    pub(super) fn sort_by_direction(
        &mut self,
        points: &[DVec3],
        scale_by: (f64, f64),
        extremes: &[usize; 6],
    ) -> Result<[u32; 4], HullError> {
        // The first tetrahedron among the axis extremes, else among all (scaled) points.
        let simplex = match simplex_among_extremes(points, extremes, scale_by) {
            Some(s) => s,
            None => {
                let scaled: Vec<DVec3> = points.iter().map(|&p| p * scale_by.0 * scale_by.1).collect();
                initial_simplex(&scaled)?
            }
        };
        // The order depends only on directions, so the keys are computed on the unscaled points
        // about the unscaled centre (a power of two keeps directions).
        let [a, b, c, d] = simplex.map(|i| points[i as usize]);
        let centre = ((a + b) + (c + d)) * 0.25;
        self.keys.clear();
        self.keys
            .extend(points.iter().map(|&p| direction_key(p - centre)));
        let tmp = super::sort_scratch(&mut self.faces, &mut self.keys_spare, points.len());
        radix_sort(&self.keys, &mut self.perm, tmp, 12);
        // The sort is stable, so the (key, index) pairs are in lexicographic order: binary
        // search finds the corners' places.
        let keys = &self.keys;
        let out = simplex.map(|i| {
            let key = (keys[i as usize], i);
            self.perm
                .binary_search_by(|&j| (keys[j as usize], j).cmp(&key))
                .map_or(NONE, |j| j as u32)
        });
        // The keys' buffer becomes the insertion order's (same length, already in memory).
        std::mem::swap(&mut self.keys, &mut self.order);
        self.release_sort_buffers();
        Ok(out)
    }

    /// Inserts every point but the tetrahedron `s` (faces 0 to 3, already built) in BRIO order.
    /// Returns `Ok(false)` when no interior point could be fixed (the caller then uses quickhull).
    pub(super) fn run_incremental(&mut self, points: &[DVec3], s: [u32; 4]) -> Result<bool, HullError> {
        let [a, b, c, d] = s.map(|i| points[i as usize]);
        let centre = ((a + b) + (c + d)) * 0.25;
        if (0..4).any(|f| self.side(points, f, centre) != Ordering::Less) {
            return Ok(false);
        }
        let walk = Walk::new(self.bounds, centre);
        let rounds = self.brio_order(points.len(), s);
        let order = std::mem::take(&mut self.order);
        let mut last = 0u32;
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        for w in rounds.windows(2) {
            for &p in &order[w[0]..w[1]] {
                let q = points[p as usize];
                let f = self.locate(points, &walk, q, last, &mut rng)?;
                match self.side(points, f, q) {
                    Ordering::Greater => {
                        self.find_visible(points, f, q);
                        self.build_cone(points, p)?;
                        last = self.new_faces[0];
                    }
                    Ordering::Equal => {
                        self.candidates.push(p);
                        last = f;
                    }
                    Ordering::Less => last = f,
                }
            }
        }
        self.order = order;
        Ok(true)
    }

    /// `self.order`: every index but `s`, in rounds that grow eightfold (the last round holds
    /// seven eighths of the points, the one before seven eighths of the rest, and so on; a
    /// point's round comes from a hash of its index), each round in index order (the presort's
    /// spatial order). Returns the rounds' boundaries in `self.order`.
    fn brio_order(&mut self, n: usize, s: [u32; 4]) -> Vec<usize> {
        // With a prefix of likely vertices, the rounds cover the prefix and the rest of the
        // points follow as one more round.
        let likely = self.likely.min(n);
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
        let mut starts = vec![0usize; rounds + 1];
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
        // Now starts[r] is the end of round r.
        let ends = starts;
        // Round boundaries, then drop the tetrahedron's corners (shifting the boundaries).
        let mut bounds = vec![0usize];
        let mut r = 0;
        let mut removed = 0;
        let mut out = 0;
        for k in 0..n {
            while r < rounds && k == ends[r] {
                bounds.push(out);
                r += 1;
            }
            let i = self.order[k];
            if s.contains(&i) {
                removed += 1;
                continue;
            }
            self.order[out] = i;
            out += 1;
        }
        while bounds.len() < rounds + 1 {
            bounds.push(out);
        }
        self.order.truncate(n - removed);
        bounds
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
        &self,
        points: &[DVec3],
        walk: &Walk,
        q: DVec3,
        start: u32,
        rng: &mut u64,
    ) -> Result<u32, HullError> {
        const NEXT: [usize; 5] = [1, 2, 0, 1, 2];
        let centre = walk.centre;
        let (w, bound) = walk.prepare(q);
        let faces = &self.faces;
        // Is `q` strictly beyond the plane through `centre`, `x` and `y` (`dx = x − c`,
        // `gy = (y − c)×w`)?
        let outside = |dx: DVec3, gy: DVec3, x: u32, y: u32| walk.outside(dx, gy, bound, points, [x, y], q);
        let mut draw = || {
            *rng ^= *rng << 13;
            *rng ^= *rng >> 7;
            *rng ^= *rng << 17;
            *rng
        };
        // The start face: its three edges from a random one, `x -> y` as `(i, NEXT[i])`.
        let face = &faces[start as usize];
        let v = face.v;
        let rel = |k: usize| points[v[k] as usize] - centre;
        let i0 = (((draw() >> 32) * 3) >> 32) as usize;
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
            let bc = bc & (!ca | (draw() & 1 == 0));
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
                return self.locate_exhaustively(points, centre, q);
            }
        }
    }

    /// The first live face whose closed cone from `centre` holds `q` (the cones tile space).
    fn locate_exhaustively(&self, points: &[DVec3], centre: DVec3, q: DVec3) -> Result<u32, HullError> {
        for (f, face) in self.faces.iter().enumerate() {
            if face.mark == super::DEAD {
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
        let bound = self.err * (w.x.abs() + w.y.abs() + w.z.abs()) * (1.0 + 8.0 * f64::EPSILON);
        (w, bound)
    }

    /// [`outside_edge`] for the corners `[x, y]` (indices into `points`), through the shared
    /// bound first: `dx = x − c`, `gy = (y − c)×w`, `(w, bound)` from [`Walk::prepare`].
    #[inline(always)]
    fn outside(&self, dx: DVec3, gy: DVec3, bound: f64, points: &[DVec3], ends: [u32; 2], q: DVec3) -> bool {
        let value = dx.dot(gy);
        if bound > TINY && value.abs() > bound {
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

/// Indices of `points` sorted along a Hilbert curve over their directions from `centre` (the
/// order [`HullBuilder::build_presorted`] wants; stable, so equal directions keep input order).
/// Points equal to `centre` or not finite come first.
///
/// ```
/// use pitsil_core::{hull::direction_order, DVec3};
/// let pts = [DVec3::X, DVec3::Y, -DVec3::X, DVec3::new(1.0, 0.01, 0.0)];
/// let order = direction_order(&pts, DVec3::ZERO);
/// assert_eq!(order.len(), 4);
/// // The two nearly parallel directions are neighbours in the order.
/// let pos = |i: u32| order.iter().position(|&k| k == i).unwrap();
/// assert_eq!(pos(0).abs_diff(pos(3)), 1);
/// ```
pub fn direction_order(points: &[DVec3], centre: DVec3) -> Vec<u32> {
    let keys: Vec<u32> = points.iter().map(|&p| direction_key(p - centre)).collect();
    let (mut order, mut tmp) = (Vec::new(), Vec::new());
    tmp.resize(keys.len(), 0);
    radix_sort(&keys, &mut order, &mut tmp, 12);
    order
}

/// Position of the direction `d` on a 2D Hilbert curve over the octahedral map of the sphere
/// (12 bits per axis); 0 for the zero vector.
fn direction_key(d: DVec3) -> u32 {
    let l1 = d.x.abs() + d.y.abs() + d.z.abs();
    if l1.is_nan() || l1 <= 0.0 || l1.is_infinite() {
        return 0;
    }
    let r = 1.0 / l1;
    let (mut u, mut v) = (d.x * r, d.y * r);
    if d.z < 0.0 {
        let (au, av) = (u.abs(), v.abs());
        u = (1.0 - av).copysign(u);
        v = (1.0 - au).copysign(v);
    }
    let quant = |t: f64| ((t + 1.0) * 2047.5).clamp(0.0, 4095.0) as u32;
    hilbert_2d(quant(u), quant(v))
}

/// Two levels of the Hilbert curve at a time: entry `state << 4 | x2 << 2 | y2` (two bits
/// of each coordinate, high bit first) holds the four-bit curve digit and the next state. A
/// state is the transform of the sub-square: bit 0 swaps x and y, bit 1 complements both.
const HILBERT: [u8; 64] = hilbert_table();

const fn hilbert_table() -> [u8; 64] {
    let mut t = [0u8; 64];
    let mut idx = 0;
    while idx < 64 {
        let (mut swap, mut comp) = ((idx >> 4) as u32 & 1, (idx >> 5) as u32 & 1);
        let (x2, y2) = ((idx >> 2) as u32 & 3, idx as u32 & 3);
        let mut digit = 0u32;
        let mut level = 0;
        while level < 2 {
            let shift = 1 - level;
            let mut xb = ((x2 >> shift) & 1) ^ comp;
            let mut yb = ((y2 >> shift) & 1) ^ comp;
            let s = (xb ^ yb) & swap;
            xb ^= s;
            yb ^= s;
            digit = (digit << 2) | ((3 * xb) ^ yb);
            let turn = yb ^ 1;
            swap ^= turn;
            comp ^= turn & xb;
            level += 1;
        }
        t[idx] = ((digit << 2) | (comp << 1) | swap) as u8;
        idx += 1;
    }
    t
}

/// Four levels at a time, composed from two steps of [`HILBERT`]: entry
/// `state << 8 | x4 << 4 | y4` holds the eight-bit curve digit and the next state.
const HILBERT4: [u16; 1024] = hilbert_table4();

const fn hilbert_table4() -> [u16; 1024] {
    let mut t = [0u16; 1024];
    let mut idx = 0;
    while idx < 1024 {
        let (state, x4, y4) = (idx >> 8, (idx >> 4) & 15, idx & 15);
        let e1 = HILBERT[(state << 4) | ((x4 >> 2) << 2) | (y4 >> 2)] as usize;
        let e2 = HILBERT[((e1 & 3) << 4) | ((x4 & 3) << 2) | (y4 & 3)] as usize;
        t[idx] = ((((e1 >> 2) << 4 | (e2 >> 2)) << 2) | (e2 & 3)) as u16;
        idx += 1;
    }
    t
}

/// Index of cell `(x, y)` along the Hilbert curve of the 2^12 × 2^12 grid.
fn hilbert_2d(x: u32, y: u32) -> u32 {
    let mut state = 0u32;
    let mut d = 0u32;
    for shift in [8, 4, 0] {
        let e = HILBERT4[((state << 8) | (((x >> shift) & 15) << 4) | ((y >> shift) & 15)) as usize];
        d = (d << 8) | u32::from(e >> 2);
        state = u32::from(e & 3);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The textbook one-level-at-a-time Hilbert index, as the reference for the table.
    fn hilbert_reference(mut x: u32, mut y: u32, n: u32) -> u32 {
        let mut d = 0;
        let mut s = n / 2;
        while s > 0 {
            let rx = u32::from(x & s != 0);
            let ry = u32::from(y & s != 0);
            d += s * s * ((3 * rx) ^ ry);
            if ry == 0 {
                if rx == 1 {
                    x = n - 1 - x;
                    y = n - 1 - y;
                }
                std::mem::swap(&mut x, &mut y);
            }
            s /= 2;
        }
        d
    }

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
            if du.dot(gv).abs() > bound && bound > TINY {
                decided_fast += 1;
            }
        }
        assert!(
            decided_fast > 100_000,
            "the shared bound decided only {decided_fast}"
        );
    }

    #[test]
    fn hilbert_table_matches_the_reference_and_is_a_curve() {
        let mut g = 12345u64;
        for _ in 0..20_000 {
            g = crate::rng::mix64(g);
            let (x, y) = ((g & 0xffff) as u32, ((g >> 16) & 0xffff) as u32);
            let (x, y) = (x & 0xfff, y & 0xfff);
            assert_eq!(hilbert_2d(x, y), hilbert_reference(x, y, 1 << 12), "{x} {y}");
        }
        // Consecutive cells of a 256 × 256 corner are neighbours.
        let mut cells: Vec<(u32, u32, u32)> = Vec::new();
        for x in 0..256 {
            for y in 0..256 {
                cells.push((hilbert_reference(x, y, 256), x, y));
            }
        }
        cells.sort_unstable();
        for w in cells.windows(2) {
            assert_eq!(w[0].1.abs_diff(w[1].1) + w[0].2.abs_diff(w[1].2), 1);
        }
    }
}
