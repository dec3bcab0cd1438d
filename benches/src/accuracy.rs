//! Helpers shared by the accuracy benchmarks (`visibility_accuracy`, `density_invariance`):
//! the meshes of `shared/data` ([`models`]), the viewpoints ([`views`]), precision / recall / F1
//! ([`Scores`]), seeded subsampling ([`subsample`]) and markdown-section output
//! ([`replace_section`]).

use pitsil_core::DVec3;
use std::path::{Path, PathBuf};

/// A benchmark mesh: a short name and its file under the data directory.
///
/// ```
/// let m = pitsil_benches::accuracy::Model { name: "cube", file: "cube.off" };
/// assert_eq!(m.name, "cube");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Model {
    /// Short name used in the tables.
    pub name: &'static str,
    /// Path relative to the data directory.
    pub file: &'static str,
}

/// The meshes (with faces) of `shared/data` used by the accuracy benchmarks, smallest first.
///
/// ```
/// let m = pitsil_benches::accuracy::models();
/// assert_eq!(m.len(), 10);
/// assert_eq!(m[0].name, "maxplanck-10k");
/// ```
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

/// The [`models`] whose names start with one of `only` (all with `None`), each with its
/// cleaned mesh ([`crate::mesh::Mesh::cleaned`]), loaded one at a time; a file that does not
/// load is skipped with a message on stderr.
///
/// ```
/// use pitsil_benches::accuracy::cleaned_models;
/// let none = ["no-such-model".to_string()];
/// assert_eq!(cleaned_models(Some(&none)).count(), 0);
/// ```
pub fn cleaned_models(only: Option<&[String]>) -> impl Iterator<Item = (Model, crate::mesh::Mesh)> + '_ {
    models()
        .into_iter()
        .filter(move |model| only.is_none_or(|o| o.iter().any(|m| model.name.starts_with(m.as_str()))))
        .filter_map(|model| match crate::mesh::load(&data_dir().join(model.file)) {
            Ok(m) => Some((model, m.cleaned().0)),
            Err(e) => {
                eprintln!("skipping {}: {e}", model.name);
                None
            }
        })
}

/// The data directory: `$PITSIL_DATA`, else `shared/data` beside the workspace checkout.
///
/// ```
/// let d = pitsil_benches::accuracy::data_dir();
/// assert!(std::env::var("PITSIL_DATA").is_ok() || d.ends_with("shared/data"));
/// ```
pub fn data_dir() -> PathBuf {
    if let Ok(d) = std::env::var("PITSIL_DATA") {
        return PathBuf::from(d);
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data")
}

/// Distance of the viewpoints from the bounding-box centre, in bounding-box diagonals.
///
/// ```
/// assert_eq!(pitsil_benches::accuracy::VIEW_DISTANCE, 2.5);
/// ```
pub const VIEW_DISTANCE: f64 = 2.5;

/// The named view directions (in the file's own coordinates): front `+z`, side `+x`, top `+y`
/// and a 3/4 view `(1, 0.6, 1)` (45° azimuth, ~23° elevation).
///
/// ```
/// let d = pitsil_benches::accuracy::view_directions();
/// assert_eq!(d[0], ("front", pitsil_core::DVec3::Z));
/// assert!(d.iter().all(|(_, v)| (v.length() - 1.0).abs() < 1e-12));
/// ```
pub fn view_directions() -> Vec<(&'static str, DVec3)> {
    vec![
        ("front", DVec3::Z),
        ("side", DVec3::X),
        ("top", DVec3::Y),
        ("3/4", DVec3::new(1.0, 0.6, 1.0).normalize()),
    ]
}

/// The viewpoints of `points`: bbox centre + [`VIEW_DISTANCE`] · diagonal · direction.
///
/// ```
/// use pitsil_core::DVec3;
/// let v = pitsil_benches::accuracy::views(&[DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0)]);
/// // Centre (1, 0, 0), diagonal 2: the front view is 5 units along +z.
/// assert_eq!(v[0], ("front", DVec3::new(1.0, 0.0, 5.0)));
/// ```
pub fn views(points: &[DVec3]) -> Vec<(&'static str, DVec3)> {
    let (c, diag) = centre_and_diagonal(points);
    view_directions()
        .into_iter()
        .map(|(n, d)| (n, c + d * (VIEW_DISTANCE * diag)))
        .collect()
}

/// Distances of the extended viewpoints from the bounding-box centre, in diagonals: near, the
/// standard [`VIEW_DISTANCE`], far.
///
/// ```
/// use pitsil_benches::accuracy::{EXTENDED_DISTANCES, VIEW_DISTANCE};
/// assert!(EXTENDED_DISTANCES.contains(&VIEW_DISTANCE));
/// ```
pub const EXTENDED_DISTANCES: [f64; 3] = [1.5, VIEW_DISTANCE, 5.0];

/// The 26 extended view directions: the unit vectors towards the faces, edges and corners of
/// the cube `[-1, 1]^3`, each with its name (`+x`, `+x-y`, `-x+y+z`, ...).
///
/// ```
/// let d = pitsil_benches::accuracy::extended_view_directions();
/// assert_eq!(d.len(), 26);
/// assert_eq!(d[0].0, "-x-y-z");
/// assert!(d.iter().all(|(_, v)| (v.length() - 1.0).abs() < 1e-12));
/// ```
pub fn extended_view_directions() -> Vec<(String, DVec3)> {
    let mut out = Vec::with_capacity(26);
    for i in -1i32..=1 {
        for j in -1i32..=1 {
            for k in -1i32..=1 {
                if (i, j, k) == (0, 0, 0) {
                    continue;
                }
                let mut name = String::new();
                for (c, axis) in [(i, 'x'), (j, 'y'), (k, 'z')] {
                    if c != 0 {
                        name.push(if c > 0 { '+' } else { '-' });
                        name.push(axis);
                    }
                }
                out.push((name, DVec3::new(i as f64, j as f64, k as f64).normalize()));
            }
        }
    }
    out
}

/// The extended viewpoints of `points`: bbox centre + distance · diagonal · direction for every
/// direction of [`extended_view_directions`] and distance of [`EXTENDED_DISTANCES`], named
/// `DIRECTION@DISTANCE`.
///
/// ```
/// use pitsil_benches::accuracy::extended_views;
/// use pitsil_core::DVec3;
/// let v = extended_views(&[DVec3::ZERO, DVec3::ONE]);
/// assert_eq!(v.len(), 78);
/// assert_eq!(v[0].0, "-x-y-z@1.5");
/// assert!((v[0].1 - DVec3::splat(0.5 - 1.5)).length() < 1e-12);
/// ```
pub fn extended_views(points: &[DVec3]) -> Vec<(String, DVec3)> {
    let (c, diag) = centre_and_diagonal(points);
    let mut out = Vec::with_capacity(78);
    for (name, d) in extended_view_directions() {
        for dist in EXTENDED_DISTANCES {
            out.push((format!("{name}@{dist}"), c + d * (dist * diag)));
        }
    }
    out
}

/// The dense γ grid of the sweeps: `−10^(−6 + k/4)` for `k = 0..=16` (4 per decade, −1e−6 to
/// −1e−2).
///
/// ```
/// let g = pitsil_benches::accuracy::dense_gamma_grid();
/// assert_eq!(g.len(), 17);
/// assert!((g[0] + 1e-6).abs() < 1e-18 && (g[16] + 1e-2).abs() < 1e-14);
/// ```
pub fn dense_gamma_grid() -> Vec<f64> {
    (0..=16).map(|k| -(10f64.powf(-6.0 + k as f64 / 4.0))).collect()
}

/// The best score of `f1` over [`dense_gamma_grid`], found by climbing from the grid value
/// nearest `start` (< 0) towards the better neighbour until two steps in a row bring no gain
/// (the F1 curves of HPR in γ are unimodal on the benchmark meshes). Returns the best γ and its
/// score, and the number of evaluations.
///
/// ```
/// use pitsil_benches::accuracy::best_on_grid;
/// // A unimodal score peaking at γ = −1e−4.
/// let f = |g: f64| 1.0 - (g.abs().log10() + 4.0).abs() / 10.0;
/// let (g, s, evals) = best_on_grid(f, -1e-3);
/// assert!((g + 1e-4).abs() < 1e-12 && (s - 1.0).abs() < 1e-12);
/// assert!(evals < 10);
/// ```
pub fn best_on_grid(f1: impl Fn(f64) -> f64, start: f64) -> (f64, f64, usize) {
    let grid = dense_gamma_grid();
    let mut cache: Vec<Option<f64>> = vec![None; grid.len()];
    let mut evals = 0;
    let mut score = |k: usize, cache: &mut Vec<Option<f64>>| {
        *cache[k].get_or_insert_with(|| {
            evals += 1;
            f1(grid[k])
        })
    };
    let k0 = ((4.0 * (start.abs().log10() + 6.0)).round().max(0.0) as usize).min(grid.len() - 1);
    let mut best = (k0, score(k0, &mut cache));
    for step in [-1i64, 1] {
        let (mut k, mut misses) = (k0 as i64, 0);
        while misses < 2 {
            k += step;
            if k < 0 || k as usize >= grid.len() {
                break;
            }
            let s = score(k as usize, &mut cache);
            if s > best.1 {
                best = (k as usize, s);
                misses = 0;
            } else {
                misses += 1;
            }
        }
    }
    (grid[best.0], best.1, evals)
}

/// Bounding-box centre and diagonal length of `points`.
///
/// ```
/// use pitsil_core::DVec3;
/// let (c, d) = pitsil_benches::accuracy::centre_and_diagonal(&[DVec3::ZERO, DVec3::new(3.0, 4.0, 0.0)]);
/// assert_eq!((c, d), (DVec3::new(1.5, 2.0, 0.0), 5.0));
/// ```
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
///
/// ```
/// let s = pitsil_benches::accuracy::Scores::default();
/// assert_eq!(s.f1, 0.0);
/// ```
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
    ///
    /// ```
    /// use pitsil_benches::accuracy::Scores;
    /// let s = Scores::of(&[0, 1], &[true, false, true, false]);
    /// assert_eq!((s.precision, s.recall, s.predicted_fraction), (0.5, 0.5, 0.5));
    /// ```
    pub fn of(predicted: &[u32], truth: &[bool]) -> Self {
        Self::counting(predicted, truth, None)
    }

    /// Scores of `predicted` against `truth` over the points where `counted` is true only
    /// (the predicted fraction is of the counted points too).
    ///
    /// ```
    /// use pitsil_benches::accuracy::Scores;
    /// let truth = [true, false, true, false];
    /// let s = Scores::of_where(&[0, 1], &truth, &[true, true, false, false]);
    /// assert_eq!((s.precision, s.recall, s.predicted_fraction), (0.5, 1.0, 1.0));
    /// ```
    pub fn of_where(predicted: &[u32], truth: &[bool], counted: &[bool]) -> Self {
        Self::counting(predicted, truth, Some(counted))
    }

    fn counting(predicted: &[u32], truth: &[bool], counted: Option<&[bool]>) -> Self {
        let mut mask = vec![false; truth.len()];
        for &i in predicted {
            mask[i as usize] = true;
        }
        let (mut tp, mut fp, mut fneg, mut total) = (0usize, 0usize, 0usize, 0usize);
        for (k, (&p, &t)) in mask.iter().zip(truth).enumerate() {
            if counted.is_some_and(|c| !c[k]) {
                continue;
            }
            total += 1;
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
            predicted_fraction: ratio(tp + fp, total),
        }
    }
}

/// The seeded random subsample of `points` keeping each point with probability `fraction`
/// (order-independent draws from [`pitsil_core::rng::uniform`]).
///
/// ```
/// use pitsil_core::DVec3;
/// let pts: Vec<DVec3> = (0..1000).map(|i| DVec3::splat(i as f64)).collect();
/// let q = pitsil_benches::accuracy::subsample(&pts, 0.25, 1);
/// assert!(q.len() > 200 && q.len() < 300);
/// assert_eq!(q, pitsil_benches::accuracy::subsample(&pts, 0.25, 1));
/// ```
pub fn subsample(points: &[DVec3], fraction: f64, seed: u64) -> Vec<DVec3> {
    points
        .iter()
        .enumerate()
        .filter(|&(i, _)| pitsil_core::rng::uniform(seed, i as u64) < fraction)
        .map(|(_, &p)| p)
        .collect()
}

/// The indices kept by [`subsample`] for a cloud of `n` points, ascending.
///
/// ```
/// use pitsil_benches::accuracy::{subsample, subsample_indices};
/// use pitsil_core::DVec3;
/// let pts: Vec<DVec3> = (0..500).map(|i| DVec3::splat(i as f64)).collect();
/// let idx = subsample_indices(pts.len(), 0.5, 3);
/// let same: Vec<DVec3> = idx.iter().map(|&i| pts[i]).collect();
/// assert_eq!(same, subsample(&pts, 0.5, 3));
/// ```
pub fn subsample_indices(n: usize, fraction: f64, seed: u64) -> Vec<usize> {
    (0..n)
        .filter(|&i| pitsil_core::rng::uniform(seed, i as u64) < fraction)
        .collect()
}

/// Replaces the text between `<!-- NAME:begin -->` and `<!-- NAME:end -->` in the markdown file
/// `path` with `body` (appending the section when absent).
///
/// ```
/// use pitsil_benches::accuracy::replace_section;
/// let path = std::env::temp_dir().join(format!("pitsil-replace-section-{}.md", std::process::id()));
/// std::fs::write(&path, "# T\n\n<!-- s:begin -->\nold\n<!-- s:end -->\ntail\n").unwrap();
/// replace_section(&path, "s", "new").unwrap();
/// let text = std::fs::read_to_string(&path).unwrap();
/// assert!(text.contains("<!-- s:begin -->\nnew\n<!-- s:end -->\ntail"));
/// std::fs::remove_file(&path).unwrap();
/// ```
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
