//! Helpers shared by the accuracy benchmarks (`visibility_accuracy`, `density_invariance`):
//! the meshes of `shared/data` ([`models`]), the viewpoints ([`views`]), precision / recall / F1
//! ([`Scores`]), seeded subsampling ([`subsample`]) and markdown-section output
//! ([`replace_section`]).

use pitsil_core::DVec3;
use std::path::{Path, PathBuf};

/// A benchmark mesh: a short name and its file under the data directory.
#[derive(Clone, Copy, Debug)]
pub struct Model {
    /// Short name used in the tables.
    pub name: &'static str,
    /// Path relative to the data directory.
    pub file: &'static str,
}

/// The meshes (with faces) of `shared/data` used by the accuracy benchmarks, smallest first.
pub fn models() -> Vec<Model> {
    [
        ("maxplanck-10k", "extra/maxplanck_remeshed10k.obj"),
        ("rocker-10k", "extra/rocker_arm.off"),
        ("armadillo-15k", "extra/odedstein_armadillo_remeshed.obj"),
        ("elephant-20k", "extra/aim_elephant.off"),
        ("bunny-36k", "stanford_bun_zipper.ply"),
        ("horse-48k", "cyberware_horse.ply"),
        ("nefertiti-50k", "extra/nefertiti.obj"),
        ("dragon-100k", "stanford_dragon_vrip_res2.ply.gz"),
        ("igea-134k", "extra/aim_igea.ply"),
        ("dragon-437k", "extra/stanford_dragon_vrip.ply.gz"),
    ]
    .into_iter()
    .map(|(name, file)| Model { name, file })
    .collect()
}

/// The data directory: `$PITSIL_DATA`, else `shared/data` beside the workspace checkout.
pub fn data_dir() -> PathBuf {
    if let Ok(d) = std::env::var("PITSIL_DATA") {
        return PathBuf::from(d);
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data")
}

/// Distance of the viewpoints from the bounding-box centre, in bounding-box diagonals.
pub const VIEW_DISTANCE: f64 = 2.5;

/// The named view directions (in the file's own coordinates): front `+z`, side `+x`, top `+y`
/// and a 3/4 view `(1, 0.6, 1)` (45° azimuth, ~23° elevation).
pub fn view_directions() -> Vec<(&'static str, DVec3)> {
    vec![
        ("front", DVec3::Z),
        ("side", DVec3::X),
        ("top", DVec3::Y),
        ("3/4", DVec3::new(1.0, 0.6, 1.0).normalize()),
    ]
}

/// The viewpoints of `points`: bbox centre + [`VIEW_DISTANCE`] · diagonal · direction.
pub fn views(points: &[DVec3]) -> Vec<(&'static str, DVec3)> {
    let (c, diag) = centre_and_diagonal(points);
    view_directions()
        .into_iter()
        .map(|(n, d)| (n, c + d * (VIEW_DISTANCE * diag)))
        .collect()
}

/// Bounding-box centre and diagonal length of `points`.
pub fn centre_and_diagonal(points: &[DVec3]) -> (DVec3, f64) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for &p in points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    ((lo + hi) / 2.0, (hi - lo).length())
}

/// Precision, recall and F1 of a predicted visible set against the ground truth.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Scores {
    /// Fraction of predicted-visible points that are truly visible.
    pub precision: f64,
    /// Fraction of truly visible points that are predicted visible.
    pub recall: f64,
    /// Harmonic mean of precision and recall.
    pub f1: f64,
    /// Fraction of all points predicted visible.
    pub predicted_fraction: f64,
}

impl Scores {
    /// Scores of the visible index set `predicted` (any order) against `truth`.
    pub fn of(predicted: &[u32], truth: &[bool]) -> Self {
        let mut mask = vec![false; truth.len()];
        for &i in predicted {
            mask[i as usize] = true;
        }
        let (mut tp, mut fp, mut fneg) = (0usize, 0usize, 0usize);
        for (&p, &t) in mask.iter().zip(truth) {
            match (p, t) {
                (true, true) => tp += 1,
                (true, false) => fp += 1,
                (false, true) => fneg += 1,
                _ => {}
            }
        }
        let ratio = |a: usize, b: usize| if b > 0 { a as f64 / b as f64 } else { 0.0 };
        let precision = ratio(tp, tp + fp);
        let recall = ratio(tp, tp + fneg);
        let f1 = if precision + recall > 0.0 {
            2.0 * precision * recall / (precision + recall)
        } else {
            0.0
        };
        Scores {
            precision,
            recall,
            f1,
            predicted_fraction: ratio(tp + fp, truth.len()),
        }
    }
}

/// The seeded random subsample of `points` keeping each point with probability `fraction`
/// (order-independent draws from [`pitsil_core::rng::uniform`]).
pub fn subsample(points: &[DVec3], fraction: f64, seed: u64) -> Vec<DVec3> {
    points
        .iter()
        .enumerate()
        .filter(|&(i, _)| pitsil_core::rng::uniform(seed, i as u64) < fraction)
        .map(|(_, &p)| p)
        .collect()
}

/// The indices kept by [`subsample`] for a cloud of `n` points, ascending.
pub fn subsample_indices(n: usize, fraction: f64, seed: u64) -> Vec<usize> {
    (0..n)
        .filter(|&i| pitsil_core::rng::uniform(seed, i as u64) < fraction)
        .collect()
}

/// Replaces the text between `<!-- NAME:begin -->` and `<!-- NAME:end -->` in the markdown file
/// `path` with `body` (appending the section when absent).
pub fn replace_section(path: &Path, name: &str, body: &str) -> std::io::Result<()> {
    let begin = format!("<!-- {name}:begin -->");
    let end = format!("<!-- {name}:end -->");
    let old = std::fs::read_to_string(path).unwrap_or_else(|_| "# Accuracy benchmarks\n".into());
    let block = format!("{begin}\n{body}\n{end}");
    let new = match (old.find(&begin), old.find(&end)) {
        (Some(a), Some(b)) if b > a => format!("{}{block}{}", &old[..a], &old[b + end.len()..]),
        _ => format!("{}\n\n{block}\n", old.trim_end()),
    };
    std::fs::write(path, new)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores_of_a_small_case() {
        let s = Scores::of(&[0, 1, 2], &[true, true, false, true]);
        assert!((s.precision - 2.0 / 3.0).abs() < 1e-12);
        assert!((s.recall - 2.0 / 3.0).abs() < 1e-12);
        assert!((s.f1 - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(s.predicted_fraction, 0.75);
    }

    #[test]
    fn subsample_is_seeded() {
        let pts: Vec<DVec3> = (0..4000).map(|i| DVec3::splat(i as f64)).collect();
        let a = subsample(&pts, 0.25, 9);
        assert_eq!(a, subsample(&pts, 0.25, 9));
        assert!((900..1100).contains(&a.len()));
    }
}
