//! Seeded, order-independent uniform draws.
//!
//! Each point `i` gets the draw `t_i = uniform(seed, i)` in `[0, 1)`: a SplitMix64 hash of the
//! seed and the index, so the draw of a point does not depend on how many other points there are,
//! on the thread that asks, or on the platform (the wasm build gives the same numbers).

/// SplitMix64 finaliser: a bijective 64-bit mix.
#[inline]
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The uniform draw in `[0, 1)` of point `index` under `seed` (53 random bits).
///
/// ```
/// let t = pitsil_core::rng::uniform(7, 42);
/// assert!((0.0..1.0).contains(&t));
/// assert_eq!(t, pitsil_core::rng::uniform(7, 42));
/// assert_ne!(t, pitsil_core::rng::uniform(8, 42));
/// ```
#[inline]
pub fn uniform(seed: u64, index: u64) -> f64 {
    let h =
        mix64(mix64(seed ^ 0x9e37_79b9_7f4a_7c15).wrapping_add(index.wrapping_mul(0x9e37_79b9_7f4a_7c15)));
    (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A seeded SplitMix64 stream, for generators in tests and benchmarks (the per-point draws of
/// the reduction use [`uniform`], which does not depend on order).
///
/// ```
/// let mut r = pitsil_core::rng::SplitMix64(1);
/// let t = r.next_f64();
/// assert!((0.0..1.0).contains(&t));
/// ```
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// Next 64 random bits.
    ///
    /// ```
    /// use pitsil_core::rng::SplitMix64;
    /// let (mut a, mut b) = (SplitMix64(9), SplitMix64(9));
    /// assert_eq!(a.next_u64(), b.next_u64()); // a seed gives one stream
    /// assert_ne!(a.next_u64(), SplitMix64(10).next_u64());
    /// ```
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        mix64(self.0)
    }
    /// Uniform in `[0, 1)` (53 random bits).
    ///
    /// ```
    /// let mut r = pitsil_core::rng::SplitMix64(3);
    /// let mean = (0..10_000).map(|_| r.next_f64()).sum::<f64>() / 10_000.0;
    /// assert!((mean - 0.5).abs() < 0.02, "{mean}");
    /// ```
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_uniform_enough() {
        let n = 100_000;
        let mut bins = [0usize; 10];
        for i in 0..n {
            let t = uniform(1, i);
            assert!((0.0..1.0).contains(&t));
            bins[(t * 10.0) as usize] += 1;
        }
        for b in bins {
            assert!((9_500..10_500).contains(&b), "{bins:?}");
        }
    }

    #[test]
    fn known_values_are_stable() {
        // Pinned so that the CLI, the library and the wasm build agree across releases.
        let v: Vec<u64> = (0..3).map(|i| (uniform(0, i) * 1e9) as u64).collect();
        assert_eq!(v, [281_761_297, 652_448_486, 701_212_109]);
        assert_eq!(SplitMix64(1).next_u64(), 10_451_216_379_200_822_465);
    }
}
