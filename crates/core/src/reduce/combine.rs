//! The labels and the selection: `V` and the jobs' hull sets combined per point, with the
//! seeded draws against the levels' tones.

use super::{cascade_jobs, CascadeJob, ReduceOptions};
use crate::rng::uniform;

/// The result of [`reduce`](crate::reduce()): per-point labels and the selection.
///
/// ```
/// use pitsil_core::{reduce, DVec3, ReduceOptions};
/// let pts: Vec<DVec3> = (0..2000)
///     .map(|i| {
///         let t = i as f64 * 2.399963;
///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
///         DVec3::new(r * t.cos(), r * t.sin(), z)
///     })
///     .collect();
/// let r = reduce(&pts, DVec3::new(0.0, 0.0, 5.0), &ReduceOptions::default()).unwrap();
/// assert_eq!(r.pit_level.len(), pts.len());
/// assert_eq!(r.pit_counts.len(), 3);
/// assert!(r.selected_indices.iter().all(|&i| r.selected[i as usize] && r.visible[i as usize]));
/// ```
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Reduction {
    /// γv actually used (the automatic choice when `Auto`).
    pub gamma_v: f64,
    /// Point i is in `V` (always true in range mode).
    pub visible: Vec<bool>,
    /// Smallest j (1-based) whose pit set holds point i, 0 if none.
    pub pit_level: Vec<u8>,
    /// Smallest j (1-based) whose silhouette set holds point i, 0 if none.
    pub sil_level: Vec<u8>,
    /// Point i is kept.
    pub selected: Vec<bool>,
    /// Indices of the kept points, ascending.
    pub selected_indices: Vec<u32>,
    /// Size of each pit level's set (before tones).
    pub pit_counts: Vec<usize>,
    /// Size of each silhouette level's set (before tones).
    pub sil_counts: Vec<usize>,
    /// Kept points per pit level (points counted at each level whose tone admits them).
    pub pit_kept: Vec<usize>,
    /// Kept points per silhouette level.
    pub sil_kept: Vec<usize>,
}

impl Reduction {
    /// Number of points in `V`.
    ///
    /// ```
    /// use pitsil_core::{reduce, DVec3, ReduceOptions};
    /// let pts: Vec<DVec3> = (0..2000)
    ///     .map(|i| {
    ///         let t = i as f64 * 2.399963;
    ///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
    ///         let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
    ///         DVec3::new(r * t.cos(), r * t.sin(), z)
    ///     })
    ///     .collect();
    /// let c = DVec3::new(0.0, 0.0, 5.0);
    /// assert!(reduce(&pts, c, &ReduceOptions::default()).unwrap().visible_count() < pts.len());
    /// let range = ReduceOptions::default().with_range(true);
    /// assert_eq!(reduce(&pts, c, &range).unwrap().visible_count(), pts.len());
    /// ```
    pub fn visible_count(&self) -> usize {
        self.visible.iter().filter(|&&v| v).count()
    }
}

/// Combines `V` and the jobs' hull sets (in [`cascade_jobs`] order) into labels and the selection.
///
/// ```
/// use pitsil_core::{reduce::combine, ReduceOptions, Level};
/// let o = ReduceOptions::default().with_pit_levels(vec![Level::new(0.5, 1.0)]).with_sil_levels(vec![]);
/// // Three visible points; the pit hull keeps point 0, so points 1 and 2 are pits.
/// let r = combine(&o, -1e-4, vec![true, true, true, false], &[vec![0]]);
/// assert_eq!(r.pit_level, vec![0, 1, 1, 0]);
/// assert_eq!(r.selected_indices, vec![1, 2]);
/// ```
pub fn combine(options: &ReduceOptions, gamma_v: f64, visible: Vec<bool>, sets: &[Vec<u32>]) -> Reduction {
    let members = SetMembers::new(visible.len(), sets.iter().map(Vec::as_slice));
    combine_with(options, gamma_v, visible, |i| members.row(i))
}

/// Which of a few sets of indices below `len` hold each index: one bit per set, the bits of an
/// index side by side (one byte per index for up to 8 sets: the cascade's 6 hulls).
pub(crate) struct SetMembers {
    bytes: usize,
    bits: Vec<u8>,
}

impl SetMembers {
    /// The members of each of `sets` (indices at or above `len` are ignored).
    pub(crate) fn new<'a>(len: usize, sets: impl ExactSizeIterator<Item = &'a [u32]>) -> Self {
        let bytes = sets.len().div_ceil(8).max(1);
        let mut bits = vec![0u8; len * bytes];
        for (j, set) in sets.enumerate() {
            for &i in set {
                if let Some(b) = bits.get_mut(i as usize * bytes + j / 8) {
                    *b |= 1 << (j % 8);
                }
            }
        }
        SetMembers { bytes, bits }
    }

    /// The membership bits of index `i`: set `j` holds it when bit `j % 8` of byte `j / 8` is
    /// set.
    #[inline]
    pub(crate) fn row(&self, i: usize) -> &[u8] {
        &self.bits[i * self.bytes..(i + 1) * self.bytes]
    }
}

/// [`combine`] with the sets given by `row(i)`: point `i`'s [`SetMembers::row`] (bit `j` for
/// the hull set of job `j`, in [`cascade_jobs`] order). The points are combined in index
/// ranges, on the thread pool when `options.parallel`, with the same result.
pub(crate) fn combine_with<'m>(
    options: &ReduceOptions,
    gamma_v: f64,
    visible: Vec<bool>,
    row: impl Fn(usize) -> &'m [u8] + Sync + Send,
) -> Reduction {
    let n = visible.len();
    let jobs = cascade_jobs(options);
    let mut out = Reduction {
        gamma_v,
        pit_level: vec![0; n],
        sil_level: vec![0; n],
        selected: vec![false; n],
        ..Default::default()
    };
    let tones: Vec<f64> = jobs
        .iter()
        .map(|job| match *job {
            CascadeJob::Pit(j) => options.pit_levels[j].tone,
            CascadeJob::Sil(j) => options.sil_levels[j].tone,
        })
        .collect();
    // Per range: how many points each job's level counts, and how many of them it keeps. A
    // visible point's sets and draw (coin tosses) decide no branch: it takes the same path
    // through every job.
    let tallies = crate::parallel::for_chunks3(
        (&mut out.pit_level, &mut out.sil_level, &mut out.selected),
        options.parallel,
        |start, pit, sil, selected| {
            let mut tally = vec![[0usize; 2]; jobs.len()];
            for k in 0..pit.len() {
                let i = start + k;
                if !visible[i] {
                    continue;
                }
                let draw = uniform(options.seed, i as u64);
                let bits = row(i);
                let (mut pit_label, mut sil_label, mut keep) = (0u8, 0u8, false);
                for (jk, job) in jobs.iter().enumerate() {
                    // In this job's level: not in its hull set.
                    let level = bits[jk / 8] >> (jk % 8) & 1 == 0;
                    let kept = level & (draw <= tones[jk]);
                    tally[jk][0] += usize::from(level);
                    tally[jk][1] += usize::from(kept);
                    keep |= kept;
                    // The label is the first level that holds the point.
                    let (label, j) = match *job {
                        CascadeJob::Pit(j) => (&mut pit_label, j),
                        CascadeJob::Sil(j) => (&mut sil_label, j),
                    };
                    *label = if level & (*label == 0) {
                        (j + 1) as u8
                    } else {
                        *label
                    };
                }
                pit[k] = pit_label;
                sil[k] = sil_label;
                selected[k] = keep;
            }
            tally
        },
    );
    let sum = |jk: usize, what: usize| tallies.iter().map(|t| t[jk][what]).sum::<usize>();
    for (jk, job) in jobs.iter().enumerate() {
        let (counts, kept) = match job {
            CascadeJob::Pit(_) => (&mut out.pit_counts, &mut out.pit_kept),
            CascadeJob::Sil(_) => (&mut out.sil_counts, &mut out.sil_kept),
        };
        counts.push(sum(jk, 0));
        kept.push(sum(jk, 1));
    }
    out.selected_indices = crate::hull::compact_mask(&out.selected);
    out.visible = visible;
    out
}
