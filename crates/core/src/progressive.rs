//! Progressive reduction: a quick preview of a view from a fixed, seeded subsample of the
//! cloud, before the full result.
//!
//! The subsample is a prefix of a seeded permutation of the point indices, so it is the same
//! for every viewpoint, thread count and platform: while a user orbits, previews of consecutive
//! views are drawn from the same points and do not flicker.
//!
//! ```
//! use pitsil_core::progressive::preview_indices;
//! let subset = preview_indices(1000, 16, 0);
//! assert_eq!(subset.len(), 63); // ⌈1000 / 16⌉
//! assert!(subset.windows(2).all(|w| w[0] < w[1]));
//! assert_eq!(subset, preview_indices(1000, 16, 0));
//! ```

use crate::rng::uniform;

/// The indices of the preview subsample of a cloud of `n` points: the first `⌈n / factor⌉`
/// entries of the permutation of `0..n` that orders the points by their draws
/// [`uniform`]`(seed, i)` (ties by index), returned in ascending order.
///
/// A `factor` of 0 or 1 gives every index. The subsample for a larger `n` is not related to the
/// one for a smaller `n`; for one cloud it never changes.
///
/// ```
/// use pitsil_core::progressive::preview_indices;
/// assert_eq!(preview_indices(5, 1, 9), vec![0, 1, 2, 3, 4]);
/// let a = preview_indices(10_000, 16, 1);
/// let b = preview_indices(10_000, 16, 2);
/// assert_eq!(a.len(), 625);
/// assert_ne!(a, b);
/// // A smaller factor's subsample holds the larger one's: both are prefixes of one permutation.
/// let quarter = preview_indices(10_000, 4, 1);
/// assert!(a.iter().all(|i| quarter.binary_search(i).is_ok()));
/// ```
pub fn preview_indices(n: usize, factor: usize, seed: u64) -> Vec<u32> {
    if factor <= 1 {
        return (0..n as u32).collect();
    }
    let m = n.div_ceil(factor);
    let mut keyed: Vec<(u64, u32)> = (0..n as u32)
        .map(|i| ((uniform(seed, u64::from(i)) * (1u64 << 53) as f64) as u64, i))
        .collect();
    if m < n {
        keyed.select_nth_unstable(m);
        keyed.truncate(m);
    }
    let mut out: Vec<u32> = keyed.into_iter().map(|(_, i)| i).collect();
    out.sort_unstable();
    out
}
