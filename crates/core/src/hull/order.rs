//! The presorts: the order the points are built in. Quickhull takes them in Morton order over
//! the bounding box; the incremental construction along a Hilbert curve over their directions
//! from the centre of its first tetrahedron ([`direction_order`] about any point, for callers
//! that sort for [`super::HullBuilder::build_presorted`]). Both are LSD radix sorts that move
//! indices only.

use super::scan::Prescale;
use super::{compact_mask, ConvexHull};
use glam::DVec3;

/// The permutation of the last presort and its keys.
#[derive(Default)]
pub(super) struct Presort {
    /// The input index of each sorted point.
    perm: Vec<u32>,
    keys: Vec<u32>,
    keys_spare: Vec<u32>,
}

impl Presort {
    /// The input indices in Morton order (10 bits per axis over the bounding box, LSD radix sort
    /// in two 15-bit passes; stable, so ties keep input order). `borrowed`: scratch to use when
    /// it is large enough.
    pub(super) fn morton(&mut self, points: &[DVec3], borrowed: &mut [u32]) {
        let (mut lo, mut hi) = (points[0], points[0]);
        for &p in points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let ext = hi - lo;
        let scale = DVec3::new(
            if ext.x > 0.0 { 1023.0 / ext.x } else { 0.0 },
            if ext.y > 0.0 { 1023.0 / ext.y } else { 0.0 },
            if ext.z > 0.0 { 1023.0 / ext.z } else { 0.0 },
        );
        let spread = |v: u32| -> u32 {
            let mut x = v & 0x3ff;
            x = (x | (x << 16)) & 0x0300_00ff;
            x = (x | (x << 8)) & 0x0300_f00f;
            x = (x | (x << 4)) & 0x030c_30c3;
            x = (x | (x << 2)) & 0x0924_9249;
            x
        };
        self.keys.clear();
        self.keys.extend(points.iter().map(|&p| {
            let q = ((p - lo) * scale).min(DVec3::splat(1023.0)).max(DVec3::ZERO);
            spread(q.x as u32) | (spread(q.y as u32) << 1) | (spread(q.z as u32) << 2)
        }));
        let tmp = scratch(borrowed, &mut self.keys_spare, points.len());
        radix_sort(&self.keys, &mut self.perm, tmp, 15);
    }

    /// The input indices along a 2D Hilbert curve over the points' directions from `centre`
    /// (see [`direction_order`]). `borrowed`: scratch to use when it is large enough.
    pub(super) fn by_direction(&mut self, points: &[DVec3], centre: DVec3, borrowed: &mut [u32]) {
        self.keys.clear();
        self.keys
            .extend(points.iter().map(|&p| direction_key(p - centre)));
        let tmp = scratch(borrowed, &mut self.keys_spare, points.len());
        radix_sort(&self.keys, &mut self.perm, tmp, 12);
    }

    /// The sorted places of the input indices `corners` (before [`Presort::take_keys`]).
    pub(super) fn places(&self, corners: [u32; 4]) -> [u32; 4] {
        // The sort is stable, so the (key, index) pairs are in lexicographic order: binary
        // search finds the corners' places.
        let keys = &self.keys;
        corners.map(|i| {
            let key = (keys[i as usize], i);
            self.perm
                .binary_search_by(|&j| (keys[j as usize], j).cmp(&key))
                .map_or(super::faces::NONE, |j| j as u32)
        })
    }

    /// The keys' buffer, for the caller to keep or drop; the sort's other scratch is freed (both
    /// are as large as the input).
    pub(super) fn take_keys(&mut self) -> Vec<u32> {
        self.keys_spare = Vec::new();
        std::mem::take(&mut self.keys)
    }

    /// `out`: the points in sorted order, prescaled.
    pub(super) fn gather(&self, points: &[DVec3], prescale: Prescale, out: &mut Vec<DVec3>) {
        out.clear();
        if prescale.is_identity() {
            out.extend(self.perm.iter().map(|&i| points[i as usize]));
        } else {
            out.extend(self.perm.iter().map(|&i| prescale.apply(points[i as usize])));
        }
    }

    /// `out`: the points in sorted order (as many as `out` holds).
    pub(super) fn gather_into(&self, points: &[DVec3], out: &mut [DVec3]) {
        for (s, &i) in out.iter_mut().zip(&self.perm) {
            *s = points[i as usize];
        }
    }

    /// A hull built on the sorted points, in input indices.
    pub(super) fn to_input_indices(&self, mut hull: ConvexHull, n: usize) -> ConvexHull {
        // Back to input indices, ascending: a mask in input order is cheaper than a sort.
        let mut is_vertex = vec![false; n];
        for &v in &hull.vertices {
            is_vertex[self.perm[v as usize] as usize] = true;
        }
        hull.vertices = compact_mask(&is_vertex);
        for t in &mut hull.triangles {
            *t = t.map(|v| self.perm[v as usize]);
        }
        hull
    }
}

/// `n` u32 of scratch for the radix sort: `borrowed` when it holds that much, else `spare`.
fn scratch<'a>(borrowed: &'a mut [u32], spare: &'a mut Vec<u32>, n: usize) -> &'a mut [u32] {
    if borrowed.len() >= n {
        &mut borrowed[..n]
    } else {
        spare.clear();
        spare.resize(n, 0);
        spare
    }
}

/// `order`: the indices `0..keys.len()` sorted by `keys[i]` (stable: equal keys keep index
/// order), for keys of `2 * bits` bits. An LSD radix sort in two passes that moves indices
/// only (the second pass reads the keys through them): three arrays of `n` u32 in all. Both
/// histograms come from one read, and a digit that is the same in every key costs no pass.
fn radix_sort(keys: &[u32], order: &mut Vec<u32>, tmp: &mut [u32], bits: u32) {
    let mask = (1u32 << bits) - 1;
    let n = keys.len();
    let mut counts = vec![0u32; 2 << bits];
    let (low, high) = counts.split_at_mut(1 << bits);
    for &k in keys {
        low[(k & mask) as usize] += 1;
        high[((k >> bits) & mask) as usize] += 1;
    }
    let offsets = |c: &mut [u32]| -> bool {
        if c.iter().any(|&x| x as usize == n) {
            return false;
        }
        let mut sum = 0u32;
        for x in c.iter_mut() {
            let t = *x;
            *x = sum;
            sum += t;
        }
        true
    };
    let sort_low = offsets(low);
    let sort_high = offsets(high);
    order.clear();
    order.resize(n, 0);
    // The low pass goes to `tmp` when the high pass follows, else straight to `order`.
    let first: &mut [u32] = if sort_high { &mut tmp[..n] } else { order };
    if sort_low {
        for (i, &k) in keys.iter().enumerate() {
            let slot = &mut low[(k & mask) as usize];
            first[*slot as usize] = i as u32;
            *slot += 1;
        }
    } else {
        for (i, x) in first.iter_mut().enumerate() {
            *x = i as u32;
        }
    }
    if sort_high {
        for &i in tmp[..n].iter() {
            let slot = &mut high[((keys[i as usize] >> bits) & mask) as usize];
            order[*slot as usize] = i;
            *slot += 1;
        }
    }
}

/// Indices of `points` sorted along a Hilbert curve over their directions from `centre` (the
/// order [`super::HullBuilder::build_presorted`] wants; stable, so equal directions keep input order).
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
    direction_order_with(points, centre, false)
}

/// [`direction_order`], its keys computed on the thread pool when `parallel` (the same order).
pub(crate) fn direction_order_with(points: &[DVec3], centre: DVec3, parallel: bool) -> Vec<u32> {
    let mut keys = Vec::new();
    crate::parallel::map_into(&mut keys, points.len(), parallel, |i| {
        direction_key(points[i] - centre)
    });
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
