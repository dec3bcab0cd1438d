//! The distinct points of a cloud: exact duplicates merged before the hulls.
//!
//! A hull reports every exact duplicate of an extreme point as a vertex, which it finds by
//! looking up each vertex among the points it dropped with an exact zero sign; on scans with
//! duplicates that lookup is a noticeable part of every hull. The images of equal points are
//! equal under every inversion, so the cascade runs its hulls once per distinct point and gives
//! each duplicate its representative's answer: the same sets, bit for bit. Coordinates are
//! compared as the hull compares them, `+0.0` and `−0.0` alike.

use crate::rng::mix64;
use glam::DVec3;

/// Which distinct point each input point is (the input points themselves stay where they are).
#[derive(Clone, Debug, Default)]
pub(crate) struct Distinct {
    /// Distinct point of each input point (empty when all points are distinct: the identity).
    of_input: Vec<u32>,
    /// Input index of each distinct point's first occurrence (empty for the identity).
    first: Vec<u32>,
    /// Whether each input point is its distinct point's first occurrence (empty for the
    /// identity): one load for [`Distinct::is_first`] where `first` takes two dependent ones.
    is_first: Vec<bool>,
}

/// The bits the hull compares: `+0.0` for both zeros.
fn key(p: DVec3) -> [u64; 3] {
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

impl Distinct {
    /// Slots of the hash table [`Distinct::of`] uses for `n` points: twice their number,
    /// rounded up to a power of two.
    pub fn table_slots(n: usize) -> usize {
        (2 * n).next_power_of_two().max(16)
    }

    /// Merges the exact duplicates of `points` (one pass over a hash table of
    /// [`Distinct::table_slots`] slots, in `scratch` when it is that long: the caller lends
    /// memory it fills later instead of this touching fresh pages). A slot holds a distinct
    /// point's index and 32 more bits of its hash, so that a probe loads a point's coordinates
    /// only when those bits match: on a cloud without duplicates, almost never.
    pub fn of(points: &[DVec3], scratch: &mut [u64]) -> Self {
        const EMPTY: u64 = u64::MAX;
        let n = points.len();
        let slots = Self::table_slots(n);
        let mask = slots - 1;
        let mut own = Vec::new();
        let table = match scratch.get_mut(..slots) {
            Some(t) => t,
            None => {
                own.resize(slots, 0);
                &mut own[..]
            }
        };
        table.fill(EMPTY);
        let mut first: Vec<u32> = Vec::with_capacity(n);
        let mut of_input: Vec<u32> = Vec::with_capacity(n);
        let mut is_first: Vec<bool> = Vec::with_capacity(n);
        for (i, &p) in points.iter().enumerate() {
            let k = key(p);
            let hash = mix64(k[0] ^ mix64(k[1] ^ mix64(k[2])));
            let tag = hash >> 32;
            let mut h = hash as usize & mask;
            let (d, new) = loop {
                let entry = table[h];
                if entry == EMPTY {
                    let d = first.len() as u32;
                    table[h] = tag << 32 | u64::from(d);
                    first.push(i as u32);
                    break (d, true);
                }
                let d = entry as u32;
                if entry >> 32 == tag && key(points[first[d as usize] as usize]) == k {
                    break (d, false);
                }
                h = (h + 1) & mask;
            };
            is_first.push(new);
            of_input.push(d);
        }
        if first.len() == n {
            return Distinct::default();
        }
        Distinct {
            of_input,
            first,
            is_first,
        }
    }

    /// Whether input point `i` is the first occurrence of its distinct point.
    #[inline]
    pub fn is_first(&self, i: usize) -> bool {
        self.is_first.is_empty() || self.is_first[i]
    }

    /// The distinct point of input point `i`.
    #[inline]
    pub fn of_input(&self, i: usize) -> u32 {
        if self.of_input.is_empty() {
            i as u32
        } else {
            self.of_input[i]
        }
    }

    /// The first input point equal to distinct point `d`.
    pub fn first_input(&self, d: u32) -> usize {
        if self.first.is_empty() {
            d as usize
        } else {
            self.first[d as usize] as usize
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_and_signed_zeros_merge() {
        let pts = [
            DVec3::new(1.0, 0.0, 2.0),
            DVec3::new(3.0, 4.0, 5.0),
            DVec3::new(1.0, -0.0, 2.0),
            DVec3::new(3.0, 4.0, 5.0),
            DVec3::new(3.0, 4.0, 5.000001),
        ];
        // With the table in lent memory and in its own.
        for lent in [Distinct::table_slots(pts.len()), 0] {
            let d = Distinct::of(&pts, &mut vec![7; lent]);
            let of: Vec<u32> = (0..5).map(|i| d.of_input(i)).collect();
            assert_eq!(of, vec![0, 1, 0, 1, 2]);
            let first: Vec<bool> = (0..5).map(|i| d.is_first(i)).collect();
            assert_eq!(first, vec![true, true, false, false, true]);
            assert_eq!(d.first_input(2), 4);
        }
        let all = Distinct::of(&pts[..2], &mut []);
        assert_eq!((all.of_input(1), all.first_input(1)), (1, 1));
        assert!(all.is_first(1));
    }
}
