//! Visibility accuracy of HPR against ray-cast ground truth on real meshes.
//!
//! ```text
//! cargo run --release -p pitsil-benches --bin visibility_accuracy -- [--models a,b] [--no-write] [--dump DIR]
//!     [--noise normal:S|iso:S --points N] [--extended [--fraction F] [--csv FILE [--full-grid]]]
//! ```
//!
//! `--noise` replaces each mesh's vertices by `N` (default 1,000,000) points sampled by area
//! with Gaussian noise of σ = `S` × diagonal ([`pitsil_benches::sampling`]); the ground truth
//! is then the visibility of each sample's clean source point
//! ([`pitsil_benches::raycast::sample_ground_truth`]), and the tables go to the
//! `noisy_visibility_accuracy` section.
//!
//! For each mesh of [`pitsil_benches::accuracy::models`] (vertices welded and cleaned, see
//! [`pitsil_benches::mesh`]) and each view of [`pitsil_benches::accuracy::views`], the ground truth comes
//! from [`pitsil_benches::raycast`]; HPR runs with the fixed γ sweep, spherical flipping with
//! radius 100× the bounding-box diagonal, and the automatic γ. The markdown tables go to stdout
//! and replace the `visibility_accuracy` section of `benches/ACCURACY.md` (unless `--no-write`).
//! `--dump DIR` also writes each cloud (`NAME.xyz.f64`, little-endian `f64` triples) and each
//! view's ground truth (`NAME.VIEW.gt`, one byte per point) for offline analysis.

use pitsil_benches::accuracy::{
    best_on_grid, centre_and_diagonal, cleaned_models, data_dir, dense_gamma_grid, extended_views, models,
    replace_section, subsample_indices, views, Scores, EXTENDED_DISTANCES, VIEW_DISTANCE,
};
use pitsil_benches::mesh::{load, CleanStats};
use pitsil_benches::raycast::{ground_truth, sample_ground_truth, Bvh};
use pitsil_benches::sampling::{noise_arg, sample_surface, Noise};
use pitsil_core::gamma::{auto_gamma, auto_gamma_with, front_sampling, FrontSampling};
use pitsil_core::{hpr, DVec3, Inversion};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// The fixed γ sweep of issue 7.
const SWEEP: [f64; 5] = [-1e-5, -3e-5, -1e-4, -3e-4, -1e-3];

/// Largest F1 shortfall of auto below the best fixed γ that still meets the target.
const TARGET: f64 = 0.02;

struct Row {
    model: String,
    view: String,
    n: usize,
    visible: f64,
    auto_gamma: f64,
    /// Sweep scores, then spherical flipping, then auto.
    scores: Vec<Option<Scores>>,
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut only: Option<Vec<String>> = None;
    let mut write = true;
    let mut dump: Option<PathBuf> = None;
    let mut noise = Noise::None;
    let mut points = 1_000_000usize;
    let mut extended = false;
    let mut csv: Option<PathBuf> = None;
    let mut full_grid = false;
    let mut fraction = 1.0;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--models" => only = it.next().map(|s| s.split(',').map(str::to_string).collect()),
            "--no-write" => write = false,
            "--dump" => dump = it.next().map(PathBuf::from),
            "--noise" => noise = noise_arg(it.next()),
            "--points" => points = it.next().and_then(|s| s.parse().ok()).expect("--points N"),
            "--extended" => extended = true,
            "--csv" => csv = it.next().map(PathBuf::from),
            "--full-grid" => full_grid = true,
            "--fraction" => fraction = it.next().and_then(|s| s.parse().ok()).expect("--fraction F"),
            other => {
                eprintln!("unknown argument {other:?}");
                std::process::exit(2);
            }
        }
    }
    if let Some(d) = &dump {
        std::fs::create_dir_all(d).expect("create dump dir");
    }
    let dir = data_dir();
    if extended {
        run_extended(
            only.as_deref(),
            noise,
            points,
            write,
            csv.as_deref(),
            full_grid,
            fraction,
        );
        return;
    }
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    for model in models() {
        if let Some(o) = &only {
            if !o.iter().any(|m| model.name.starts_with(m.as_str())) {
                continue;
            }
        }
        let t0 = Instant::now();
        let raw = match load(&dir.join(model.file)) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("skipping {}: {e}", model.name);
                continue;
            }
        };
        let (mesh, stats) = raw.cleaned();
        let CleanStats {
            welded,
            unreferenced,
            degenerate_triangles,
        } = stats;
        notes.push(format!(
            "| {} | `{}` | {} | {} | {welded} | {unreferenced} | {degenerate_triangles} |",
            model.name,
            model.file,
            raw.vertices.len(),
            mesh.vertices.len()
        ));
        let bvh = Bvh::new(&mesh);
        eprintln!(
            "{}: {} vertices, {} triangles, loaded + BVH in {:.1}s",
            model.name,
            mesh.vertices.len(),
            mesh.triangles.len(),
            t0.elapsed().as_secs_f64()
        );
        let sample = (noise != Noise::None).then(|| sample_surface(&mesh, points, 2, noise));
        let points = sample.as_ref().map_or(&mesh.vertices, |s| &s.points);
        let (_, diag) = centre_and_diagonal(points);
        if let Some(d) = &dump {
            let bytes: Vec<u8> = points
                .iter()
                .flat_map(|p| [p.x, p.y, p.z])
                .flat_map(f64::to_le_bytes)
                .collect();
            std::fs::write(d.join(format!("{}.xyz.f64", model.name)), bytes).expect("dump");
        }
        for (view, c) in views(&mesh.vertices) {
            let t1 = Instant::now();
            let gt = match &sample {
                Some(s) => sample_ground_truth(&mesh, &bvh, s, c),
                None => ground_truth(&mesh, &bvh, c),
            };
            let t_gt = t1.elapsed().as_secs_f64();
            if let Some(d) = &dump {
                let bytes: Vec<u8> = gt.iter().map(|&g| g as u8).collect();
                let v = view.replace('/', "-");
                std::fs::write(d.join(format!("{}.{v}.gt", model.name)), bytes).expect("dump");
            }
            let g_auto = auto_gamma(points, c);
            let mut inversions: Vec<Inversion> = SWEEP
                .iter()
                .map(|&gamma| Inversion::Exponential { gamma })
                .collect();
            inversions.push(Inversion::SphericalFlip { radius: 100.0 * diag });
            inversions.push(Inversion::Exponential { gamma: g_auto });
            let t2 = Instant::now();
            let scores: Vec<Option<Scores>> = inversions
                .iter()
                .map(|&inv| match hpr(points, c, inv) {
                    Ok(v) => Some(Scores::of(&v, &gt)),
                    Err(e) => {
                        eprintln!("  hpr {inv:?} failed: {e}");
                        None
                    }
                })
                .collect();
            let row = Row {
                model: model.name.to_string(),
                view: view.to_string(),
                n: points.len(),
                visible: gt.iter().filter(|&&g| g).count() as f64 / gt.len() as f64,
                auto_gamma: g_auto,
                scores,
            };
            eprintln!(
                "  {view}: GT {:.1}% visible ({t_gt:.1}s), HPR x{} {:.1}s, {}",
                100.0 * row.visible,
                inversions.len(),
                t2.elapsed().as_secs_f64(),
                summary_line(&row)
            );
            rows.push(row);
        }
    }
    let mut md = render(&rows, &notes);
    let section = if noise == Noise::None {
        "visibility_accuracy"
    } else {
        md = md.replacen(
            "## Visibility accuracy (HPR vs ray-cast ground truth)",
            &format!(
                "## Visibility accuracy on noisy samples\n\nEach mesh sampled at {points} points by area (seed 2) with {} noise \
                 (σ as a fraction of the diagonal); a sample is visible iff its clean source point is. Command: \
                 `cargo run --release -p pitsil-benches --bin visibility_accuracy -- --noise {}:{} --points {points}`.",
                noise.label(),
                if matches!(noise, Noise::Normal(_)) { "normal" } else { "iso" },
                noise.sigma()
            ),
            1,
        );
        md = md.replacen(
            "Command: `cargo run --release -p pitsil-benches --bin visibility_accuracy`\n\n",
            "",
            1,
        );
        "noisy_visibility_accuracy"
    };
    println!("{md}");
    if write {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("ACCURACY.md");
        replace_section(&path, section, &md).expect("write ACCURACY.md");
        eprintln!("wrote {}", path.display());
    }
}

fn f1(s: &Option<Scores>) -> f64 {
    s.map_or(f64::NAN, |s| s.f1)
}

/// Best sweep F1 and its γ.
fn best_fixed(row: &Row) -> (f64, f64) {
    let mut best = (f64::NAN, f64::NEG_INFINITY);
    for (g, s) in SWEEP.iter().zip(&row.scores) {
        if f1(s) > best.1 {
            best = (*g, f1(s));
        }
    }
    best
}

fn summary_line(row: &Row) -> String {
    let (bg, bf) = best_fixed(row);
    let auto = f1(&row.scores[SWEEP.len() + 1]);
    format!(
        "auto γ {:.2e} F1 {auto:.3}, best fixed {bg:.0e} F1 {bf:.3}, Δ {:+.3}",
        row.auto_gamma,
        auto - bf
    )
}

fn render(rows: &[Row], notes: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Visibility accuracy (HPR vs ray-cast ground truth)\n\n\
         Command: `cargo run --release -p pitsil-benches --bin visibility_accuracy`\n\n\
         Viewpoints: bounding-box centre + {VIEW_DISTANCE} × diagonal × direction; front `+z`, side `+x`, \
         top `+y`, 3/4 `(1, 0.6, 1)/‖·‖`, in each file's own coordinates. Ground truth: a vertex is \
         visible iff the segment from the viewpoint to it hits no triangle before `t = 1 − 1e−6` \
         (triangles incident to the vertex ignored). SF = spherical flipping with R = 100 × diagonal. \
         Target: auto F1 ≥ best fixed F1 − {TARGET}.\n"
    );
    let _ = writeln!(s, "### F1\n");
    let mut head = String::from("| model | view | n | GT visible | auto γ |");
    let mut rule = String::from("|---|---|---:|---:|---:|");
    for g in SWEEP {
        let _ = write!(head, " {g:.0e} |");
        rule.push_str("---:|");
    }
    head.push_str(" SF | auto | best fixed | auto − best | target |");
    rule.push_str("---:|---:|---:|---:|---|");
    let _ = writeln!(s, "{head}\n{rule}");
    let mut met = 0;
    let mut worst = f64::INFINITY;
    for r in rows {
        let (bg, bf) = best_fixed(r);
        let auto = f1(&r.scores[SWEEP.len() + 1]);
        let d = auto - bf;
        let ok = d >= -TARGET;
        met += ok as usize;
        worst = worst.min(d);
        let _ = write!(
            s,
            "| {} | {} | {} | {:.1}% | {:.2e} |",
            r.model,
            r.view,
            r.n,
            100.0 * r.visible,
            r.auto_gamma
        );
        for (k, sc) in r.scores.iter().enumerate() {
            let v = f1(sc);
            if k < SWEEP.len() && v == bf {
                let _ = write!(s, " **{v:.3}** |");
            } else {
                let _ = write!(s, " {v:.3} |");
            }
        }
        let _ = writeln!(
            s,
            " {bf:.3} ({bg:.0e}) | {d:+.3} | {} |",
            if ok { "met" } else { "MISSED" }
        );
    }
    let _ = writeln!(
        s,
        "\nTarget met on {met} of {} model/view pairs; worst auto − best fixed: {worst:+.3}.\n",
        rows.len()
    );
    let _ = writeln!(s, "### Precision / recall / F1 / predicted-visible fraction\n");
    let mut head = String::from("| model | view |");
    let mut rule = String::from("|---|---|");
    for g in SWEEP {
        let _ = write!(head, " {g:.0e} |");
        rule.push_str("---|");
    }
    head.push_str(" SF | auto |");
    rule.push_str("---|---|");
    let _ = writeln!(s, "{head}\n{rule}");
    for r in rows {
        let _ = write!(s, "| {} | {} |", r.model, r.view);
        for sc in &r.scores {
            match sc {
                Some(x) => {
                    let _ = write!(
                        s,
                        " {:.3} / {:.3} / {:.3} / {:.2} |",
                        x.precision, x.recall, x.f1, x.predicted_fraction
                    );
                }
                None => s.push_str(" error |"),
            }
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "\n### Meshes\n\nExact duplicate vertices are welded into one point (faces remapped); vertices \
         referenced by no face are dropped (they are not on the surface, so their visibility is \
         undefined); faces made degenerate by welding are dropped.\n\n\
         | model | file | file vertices | points used | welded | unreferenced | degenerate faces |\n\
         |---|---|---:|---:|---:|---:|---:|"
    );
    for n in notes {
        let _ = writeln!(s, "{n}");
    }
    s
}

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
}

/// The `--extended` run (see the module docs).
fn run_extended(
    only: Option<&[String]>,
    noise: Noise,
    points: usize,
    write: bool,
    csv: Option<&std::path::Path>,
    full_grid: bool,
    fraction: f64,
) {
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
                let score = |g: f64| {
                    hpr(cloud, c, Inversion::Exponential { gamma: g })
                        .map(|v| Scores::of(&v, &gt))
                        .unwrap_or_default()
                };
                let auto_gamma = auto_gamma_with(cloud, c, &noise);
                let auto = score(auto_gamma);
                let (best_gamma, best_f1, _) = best_on_grid(|g| score(g).f1, auto_gamma);
                let curve = if full_grid {
                    dense_gamma_grid().into_iter().map(|g| score(g).f1).collect()
                } else {
                    Vec::new()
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
                    model: model.name.to_string(),
                    view: view.clone(),
                    auto_gamma,
                    auto,
                    best_gamma,
                    best_f1,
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
    s
}

/// The `--csv` rows of `cases`, with the header when `header`.
fn csv_rows(cases: &[Case], header: bool) -> String {
    let mut out = String::new();
    if header {
        out.push_str(
            "model,view,auto_gamma,auto_precision,auto_recall,auto_f1,best_gamma,best_f1,\
             solid_angle,front_points,points,depth_range,noise_ratio,noise_part,curve\n",
        );
    }
    for c in cases {
        let (omega, nf, n) = c
            .sampling
            .map_or((f64::NAN, 0, 0), |s| (s.solid_angle, s.front_points, s.points));
        let curve: Vec<String> = c.curve.iter().map(|f| format!("{f:.4}")).collect();
        let _ = writeln!(
            out,
            "{},{},{:.4e},{:.4},{:.4},{:.4},{:.4e},{:.4},{omega:.6e},{nf},{n},{:.5},{:.5},{:.5},{}",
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
            curve.join(";")
        );
    }
    out
}
