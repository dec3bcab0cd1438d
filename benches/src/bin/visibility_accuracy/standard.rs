//! The four standard views of every mesh: the fixed γ sweep, spherical flipping and the
//! automatic γ, on all points and on the thin points.

use crate::{auto_visible, thin_mask, thin_points_note, Args, Tally, MIN_THIN_VISIBLE, TARGET};
use pitsil_benches::accuracy::{
    centre_and_diagonal, data_dir, models, replace_section, views, Scores, VIEW_DISTANCE,
};
use pitsil_benches::mesh::{load, CleanStats};
use pitsil_benches::raycast::{ground_truth, sample_ground_truth, Bvh};
use pitsil_benches::sampling::{sample_surface, Noise};
use pitsil_core::{hpr, Inversion};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// The fixed γ sweep of issue 7.
const SWEEP: [f64; 5] = [-1e-5, -3e-5, -1e-4, -3e-4, -1e-3];

struct Row {
    model: String,
    view: String,
    n: usize,
    visible: f64,
    auto_gamma: f64,
    /// Sweep scores, then spherical flipping, then auto.
    scores: Vec<Option<Scores>>,
    /// The same scores over the thin points only ([`pitsil_benches::thickness`]).
    thin_scores: Vec<Option<Scores>>,
    /// Thin points visible in the ground truth.
    thin_visible: usize,
}

/// The standard run (see the crate docs).
pub(crate) fn run(args: &Args) {
    let Args {
        only,
        write,
        dump,
        noise,
        points,
        ..
    } = args;
    let (write, noise, points) = (*write, *noise, *points);
    let dir = data_dir();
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
        let thin = thin_mask(&mesh, &bvh, sample.as_ref());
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
            let (g_auto, auto_set) = auto_visible(points, c, &pitsil_core::noise::NoiseScale::of(points));
            let mut inversions: Vec<Inversion> = SWEEP
                .iter()
                .map(|&gamma| Inversion::Exponential { gamma })
                .collect();
            inversions.push(Inversion::SphericalFlip { radius: 100.0 * diag });
            let t2 = Instant::now();
            let mut visible: Vec<Option<Vec<u32>>> = inversions
                .iter()
                .map(|&inv| match hpr(points, c, inv) {
                    Ok(v) => Some(v),
                    Err(e) => {
                        eprintln!("  hpr {inv:?} failed: {e}");
                        None
                    }
                })
                .collect();
            // The automatic γv's set last.
            visible.push(Some(auto_set));
            let scores = visible
                .iter()
                .map(|v| v.as_ref().map(|v| Scores::of(v, &gt)))
                .collect();
            let thin_scores = visible
                .iter()
                .map(|v| v.as_ref().map(|v| Scores::of_where(v, &gt, &thin)))
                .collect();
            let row = Row {
                model: model.name.to_string(),
                view: view.to_string(),
                n: points.len(),
                visible: gt.iter().filter(|&&g| g).count() as f64 / gt.len() as f64,
                auto_gamma: g_auto,
                scores,
                thin_scores,
                thin_visible: gt.iter().zip(&thin).filter(|&(&g, &t)| g && t).count(),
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
    s.push_str(&sweep_header(
        (
            "| model | view | n | GT visible | auto γ |",
            "|---|---|---:|---:|---:|",
        ),
        "---:|",
        (
            " SF | auto | best fixed | auto − best | target |",
            "---:|---:|---:|---:|---|",
        ),
    ));
    let mut tally = Tally::default();
    for r in rows {
        let (bg, bf) = best_fixed(r);
        let auto = f1(&r.scores[SWEEP.len() + 1]);
        let d = auto - bf;
        let ok = tally.add(d);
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
        "\nTarget met on {} of {} model/view pairs; worst auto − best fixed: {:+.3}.\n",
        tally.met, tally.counted, tally.worst
    );
    let _ = writeln!(s, "### Precision / recall / F1 / predicted-visible fraction\n");
    s.push_str(&sweep_header(
        ("| model | view |", "|---|---|"),
        "---|",
        (" SF | auto |", "---|---|"),
    ));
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
    s.push_str(&render_standard_thin(rows));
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

/// A table's header and rule lines: the `lead` columns, one column per γ of the sweep (each
/// with the rule cell `cell`), then the `tail` columns; each part as (header, rule).
fn sweep_header(lead: (&str, &str), cell: &str, tail: (&str, &str)) -> String {
    let (mut head, mut rule) = (lead.0.to_string(), lead.1.to_string());
    for g in SWEEP {
        let _ = write!(head, " {g:.0e} |");
        rule.push_str(cell);
    }
    format!("{head}{}\n{rule}{}\n", tail.0, tail.1)
}

/// The thin-part table of the standard views: F1 over the thin points only.
fn render_standard_thin(rows: &[Row]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n### Thin parts\n\n\
         {} \
         Target: the automatic γ's thin F1 ≥ that of the best fixed γ (best on all points, table \
         above) − {TARGET}. `best thin`: the best thin F1 of the sweep, which need not be the best \
         γ on all points.\n\n\
         | model | view | thin visible | auto | best fixed | best thin | auto − best fixed | target |\n\
         |---|---|---:|---:|---:|---:|---:|---|",
        thin_points_note()
    );
    let mut tally = Tally::default();
    for r in rows.iter().filter(|r| r.thin_visible >= MIN_THIN_VISIBLE) {
        let (bg, _) = best_fixed(r);
        let k = SWEEP.iter().position(|&g| g == bg);
        let at_best = k.map_or(f64::NAN, |k| f1(&r.thin_scores[k]));
        let (thin_g, thin_best) = SWEEP.iter().zip(&r.thin_scores).map(|(&g, sc)| (g, f1(sc))).fold(
            (f64::NAN, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        );
        let auto = f1(&r.thin_scores[SWEEP.len() + 1]);
        let d = auto - at_best;
        let ok = tally.add(d);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {auto:.3} | {at_best:.3} ({bg:.0e}) | {thin_best:.3} ({thin_g:.0e}) | {d:+.3} | {} |",
            r.model,
            r.view,
            r.thin_visible,
            if ok { "met" } else { "MISSED" }
        );
    }
    let _ = writeln!(
        s,
        "\nThin-part target met on {} of {} model/view pairs; worst auto − best fixed: {:+.3}.",
        tally.met, tally.counted, tally.worst
    );
    s
}
