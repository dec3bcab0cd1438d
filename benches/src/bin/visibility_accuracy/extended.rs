//! The 78 extended viewpoints of every mesh: the automatic γ against the best of the dense γ
//! grid, on all points and on the thin points, and the `--csv` rows.

use crate::{auto_visible, thin_mask, thin_points_note, Args, MIN_THIN_VISIBLE, TARGET};
use pitsil_benches::accuracy::{
    best_on_grid, cleaned_models, dense_gamma_grid, extended_views, replace_section, subsample_indices,
    Scores, EXTENDED_DISTANCES,
};
use pitsil_benches::raycast::{ground_truth, sample_ground_truth, Bvh};
use pitsil_benches::sampling::{sample_surface, Noise};
use pitsil_core::gamma::{front_sampling, FrontSampling};
use pitsil_core::{hpr, DVec3, Inversion};
use rayon::prelude::*;
use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::rc::Rc;
use std::time::Instant;

/// One case of the extended views: the automatic γ against the best of the dense grid.
struct Case {
    model: String,
    view: String,
    auto_gamma: f64,
    auto: Scores,
    best_gamma: f64,
    best_f1: f64,
    /// The sampling measurements behind the automatic γ.
    sampling: Option<FrontSampling>,
    /// `ln(r_max / r_min)` of the distances from the viewpoint.
    depth_range: f64,
    /// The cloud's noise at two scales ([`pitsil_core::noise::NoiseScale`]).
    noise: pitsil_core::noise::NoiseScale,
    /// F1 on every value of the dense grid (`--full-grid` only).
    curve: Vec<f64>,
    /// F1 on the thin points on every value of the dense grid (`--full-grid` only).
    thin_curve: Vec<f64>,
    /// Points HPR keeps on every value of the dense grid (`--full-grid` only): what a fit can
    /// read without the ground truth.
    kept_curve: Vec<usize>,
    /// Thin points ([`pitsil_benches::thickness`]) of the cloud, and of the cloud's points.
    thin_points: (usize, usize),
    /// Thin points visible in the ground truth.
    thin_visible: usize,
    /// The automatic γ's scores on the thin points only.
    auto_thin: Scores,
    /// F1 on the thin points of the γ that is best on all points (`best_gamma`).
    thin_at_best: f64,
    /// The best F1 on the thin points over the dense grid, and its γ.
    best_thin_f1: f64,
    best_thin_gamma: f64,
}

/// The `--extended` run (see the crate docs).
pub(crate) fn run(args: &Args) {
    let Args {
        noise,
        points,
        write,
        full_grid,
        fraction,
        ..
    } = *args;
    let (only, csv) = (args.only.as_deref(), args.csv.as_deref());
    let mut cases: Vec<Case> = Vec::new();
    let mut model_names = Vec::new();
    if let Some(path) = csv {
        std::fs::write(path, "").expect("write --csv");
    }
    for (model, mesh) in cleaned_models(only) {
        let t0 = Instant::now();
        let bvh = Bvh::new(&mesh);
        let sample = (noise != Noise::None).then(|| sample_surface(&mesh, points, 2, noise));
        let keep = subsample_indices(
            sample.as_ref().map_or(mesh.vertices.len(), |s| s.points.len()),
            fraction,
            1,
        );
        let cloud: Vec<DVec3> = {
            let all = sample.as_ref().map_or(&mesh.vertices, |s| &s.points);
            keep.iter().map(|&i| all[i]).collect()
        };
        let cloud = &cloud;
        let noise = pitsil_core::noise::NoiseScale::of(cloud);
        let thin: Vec<bool> = {
            let all = thin_mask(&mesh, &bvh, sample.as_ref());
            keep.iter().map(|&i| all[i]).collect()
        };
        let thin = &thin;
        let thin_points = (thin.iter().filter(|&&t| t).count(), cloud.len());
        let views = extended_views(&mesh.vertices);
        let mut done: Vec<Case> = views
            .par_iter()
            .map(|(view, c)| {
                let c = *c;
                let gt_all = match &sample {
                    Some(s) => sample_ground_truth(&mesh, &bvh, s, c),
                    None => ground_truth(&mesh, &bvh, c),
                };
                let gt: Vec<bool> = keep.iter().map(|&i| gt_all[i]).collect();
                // Visible sets by γ, each hull computed once for both scores.
                let hulls: RefCell<HashMap<u64, Rc<Vec<u32>>>> = RefCell::default();
                let visible = |g: f64| -> Rc<Vec<u32>> {
                    let found = hulls.borrow().get(&g.to_bits()).cloned();
                    found.unwrap_or_else(|| {
                        let v =
                            Rc::new(hpr(cloud, c, Inversion::Exponential { gamma: g }).unwrap_or_default());
                        hulls.borrow_mut().insert(g.to_bits(), v.clone());
                        v
                    })
                };
                let score = |g: f64| Scores::of(&visible(g), &gt);
                let thin_score = |g: f64| Scores::of_where(&visible(g), &gt, thin);
                let (auto_gamma, auto_set) = auto_visible(cloud, c, &noise);
                let auto = Scores::of(&auto_set, &gt);
                let (best_gamma, best_f1, _) = best_on_grid(|g| score(g).f1, auto_gamma);
                let (best_thin_gamma, best_thin_f1, _) = best_on_grid(|g| thin_score(g).f1, auto_gamma);
                let (curve, thin_curve, kept_curve) = if full_grid {
                    let grid = dense_gamma_grid();
                    (
                        grid.iter().map(|&g| score(g).f1).collect(),
                        grid.iter().map(|&g| thin_score(g).f1).collect(),
                        grid.iter().map(|&g| visible(g).len()).collect(),
                    )
                } else {
                    (Vec::new(), Vec::new(), Vec::new())
                };
                let (lo, hi) = cloud.iter().fold((f64::INFINITY, 0f64), |(lo, hi), p| {
                    let r = (*p - c).length();
                    (lo.min(r), hi.max(r))
                });
                Case {
                    sampling: front_sampling(cloud, c),
                    depth_range: (hi / lo).ln(),
                    noise,
                    curve,
                    thin_curve,
                    kept_curve,
                    model: model.name.to_string(),
                    view: view.clone(),
                    auto_gamma,
                    auto,
                    best_gamma,
                    best_f1,
                    thin_points,
                    thin_visible: gt.iter().zip(thin).filter(|&(&g, &t)| g && t).count(),
                    auto_thin: Scores::of_where(&auto_set, &gt, thin),
                    thin_at_best: thin_score(best_gamma).f1,
                    best_thin_f1,
                    best_thin_gamma,
                }
            })
            .collect();
        let worst = done
            .iter()
            .min_by(|a, b| (a.auto.f1 - a.best_f1).total_cmp(&(b.auto.f1 - b.best_f1)))
            .map(|c| format!("{} {:+.3}", c.view, c.auto.f1 - c.best_f1))
            .unwrap_or_default();
        eprintln!(
            "{}: {} views in {:.1}s, worst {worst}",
            model.name,
            done.len(),
            t0.elapsed().as_secs_f64()
        );
        if let Some(path) = csv {
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(path)
                .expect("open --csv");
            std::io::Write::write_all(&mut f, csv_rows(&done, cases.is_empty()).as_bytes())
                .expect("write --csv");
        }
        model_names.push(model.name.to_string());
        cases.append(&mut done);
    }
    let md = render_extended(&cases, &model_names, noise, points);
    println!("{md}");
    if write {
        let section = if noise == Noise::None {
            "extended_visibility_accuracy"
        } else {
            "noisy_extended_visibility_accuracy"
        };
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("ACCURACY.md");
        replace_section(&path, section, &md).expect("write ACCURACY.md");
        eprintln!("wrote {}", path.display());
    }
}

fn render_extended(cases: &[Case], model_names: &[String], noise: Noise, points: usize) -> String {
    let mut s = String::new();
    let distances = EXTENDED_DISTANCES.map(|d| d.to_string()).join(", ");
    if noise == Noise::None {
        let _ = writeln!(
            s,
            "## Visibility accuracy from 78 viewpoints\n\n\
             Command: `cargo run --release -p pitsil-benches --bin visibility_accuracy -- --extended`\n"
        );
    } else {
        let _ = writeln!(
            s,
            "## Visibility accuracy from 78 viewpoints, noisy samples\n\n\
             Command: `cargo run --release -p pitsil-benches --bin visibility_accuracy -- --extended --noise {}:{} --points {points}`\n\n\
             Each mesh sampled at {points} points by area (seed 2) with {} noise (σ as a fraction of the \
             diagonal); a sample is visible iff its clean source point is.\n",
            if matches!(noise, Noise::Normal(_)) { "normal" } else { "iso" },
            noise.sigma(),
            noise.label()
        );
    }
    let _ = writeln!(
        s,
        "Viewpoints: bounding-box centre + distance × diagonal × direction, for the 26 directions \
         towards the faces, edges and corners of a cube (`+x`, `+x-y`, `-x+y+z`, ...) and distances \
         {distances}; ground truth as above. Best fixed = the best F1 over the dense grid \
         −10^(−6+k/4), k = 0…16, found by climbing from the grid value nearest the automatic γ. \
         Target: auto F1 ≥ best fixed F1 − {TARGET}.\n\n\
         | model | cases | target met | mean auto F1 | mean auto − best | worst auto − best | worst view | its auto γ | its best γ |\n\
         |---|---:|---:|---:|---:|---:|---|---:|---:|"
    );
    let (mut all, mut all_met, mut all_worst) = (0, 0, f64::INFINITY);
    for m in model_names {
        let mine: Vec<&Case> = cases.iter().filter(|c| &c.model == m).collect();
        if mine.is_empty() {
            continue;
        }
        let gap = |c: &Case| c.auto.f1 - c.best_f1;
        let met = mine.iter().filter(|c| gap(c) >= -TARGET).count();
        let worst = mine
            .iter()
            .copied()
            .min_by(|a, b| gap(a).total_cmp(&gap(b)))
            .expect("non-empty");
        let n = mine.len() as f64;
        let _ = writeln!(
            s,
            "| {m} | {} | {met} | {:.3} | {:+.3} | {:+.3} | `{}` | {:.2e} | {:.1e} |",
            mine.len(),
            mine.iter().map(|c| c.auto.f1).sum::<f64>() / n,
            mine.iter().map(|c| gap(c)).sum::<f64>() / n,
            gap(worst),
            worst.view,
            worst.auto_gamma,
            worst.best_gamma
        );
        all += mine.len();
        all_met += met;
        all_worst = all_worst.min(gap(worst));
    }
    let _ = writeln!(
        s,
        "\nTarget met on {all_met} of {all} model/viewpoint cases; worst auto − best fixed: {all_worst:+.3}."
    );
    s.push_str(&render_thin(cases, model_names));
    s
}

/// The thin-part table of the extended run: F1 over the thin points only.
fn render_thin(cases: &[Case], model_names: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n### Thin parts\n\n\
         {} \
         `vs best γ`: against the thin-part F1 of the γ best on all points; `vs best thin`: against \
         the best thin-part F1 of any γ of the dense grid. Target as above (0.02).\n\n\
         | model | thin points | cases | met vs best γ | met vs best thin | mean auto thin F1 | worst auto − best thin | worst view | its auto γ | its best thin γ |\n\
         |---|---:|---:|---:|---:|---:|---:|---|---:|---:|",
        thin_points_note()
    );
    let (mut all, mut met_best, mut met_thin, mut all_worst) = (0, 0, 0, f64::INFINITY);
    for m in model_names {
        let mine: Vec<&Case> = cases
            .iter()
            .filter(|c| &c.model == m && c.thin_visible >= MIN_THIN_VISIBLE)
            .collect();
        let Some(worst) = mine
            .iter()
            .copied()
            .min_by(|a, b| (a.auto_thin.f1 - a.best_thin_f1).total_cmp(&(b.auto_thin.f1 - b.best_thin_f1)))
        else {
            let _ = writeln!(s, "| {m} | | 0 | | | | | | | |");
            continue;
        };
        let (thin, points) = worst.thin_points;
        let vs_best = mine
            .iter()
            .filter(|c| c.auto_thin.f1 >= c.thin_at_best - TARGET)
            .count();
        let vs_thin = mine
            .iter()
            .filter(|c| c.auto_thin.f1 >= c.best_thin_f1 - TARGET)
            .count();
        let gap = worst.auto_thin.f1 - worst.best_thin_f1;
        let _ = writeln!(
            s,
            "| {m} | {thin} ({:.1}%) | {} | {vs_best} | {vs_thin} | {:.3} | {gap:+.3} | `{}` | {:.2e} | {:.1e} |",
            100.0 * thin as f64 / points.max(1) as f64,
            mine.len(),
            mine.iter().map(|c| c.auto_thin.f1).sum::<f64>() / mine.len() as f64,
            worst.view,
            worst.auto_gamma,
            worst.best_thin_gamma
        );
        all += mine.len();
        met_best += vs_best;
        met_thin += vs_thin;
        all_worst = all_worst.min(gap);
    }
    let _ = writeln!(
        s,
        "\nOn the thin parts the automatic γ is within 0.02 F1 of the best γ's on {met_best} of {all} \
         cases, and of the best thin-part F1 of any γ on {met_thin}; worst auto − best thin: {all_worst:+.3}."
    );
    s
}

/// The `--csv` rows of `cases`, with the header when `header`.
fn csv_rows(cases: &[Case], header: bool) -> String {
    let mut out = String::new();
    if header {
        out.push_str(
            "model,view,auto_gamma,auto_precision,auto_recall,auto_f1,best_gamma,best_f1,\
             solid_angle,front_points,points,near_behind,depth_range,noise_ratio,noise_part,curve,\
             thin_visible,thin_curve,kept_curve\n",
        );
    }
    for c in cases {
        let (omega, nf, n, behind) = c.sampling.map_or((f64::NAN, 0, 0, f64::NAN), |s| {
            (s.solid_angle, s.front_points, s.points, s.near_behind)
        });
        let curve: Vec<String> = c.curve.iter().map(|f| format!("{f:.4}")).collect();
        let thin_curve: Vec<String> = c.thin_curve.iter().map(|f| format!("{f:.4}")).collect();
        let kept_curve: Vec<String> = c.kept_curve.iter().map(|k| k.to_string()).collect();
        let _ = writeln!(
            out,
            "{},{},{:.4e},{:.4},{:.4},{:.4},{:.4e},{:.4},{omega:.6e},{nf},{n},{behind:.5},{:.5},{:.5},{:.5},{},{},{},{}",
            c.model,
            c.view,
            c.auto_gamma,
            c.auto.precision,
            c.auto.recall,
            c.auto.f1,
            c.best_gamma,
            c.best_f1,
            c.depth_range,
            c.noise.ratio,
            c.noise.noise_part(),
            curve.join(";"),
            c.thin_visible,
            thin_curve.join(";"),
            kept_curve.join(";")
        );
    }
    out
}
