//! Density invariance of the default reduction (automatic γv).
//!
//! ```text
//! cargo run --release -p pitsil-benches --bin density_invariance -- [--models a,b] [--no-write]
//!     [--sil s1,s2,s3] [--pit e1,e2,e3] [--pit-gamma g1,g2,g3] [--gamma-scale k]
//! ```
//!
//! `--sil` / `--pit` replace the divisors of the default options' silhouette / pit levels (tones
//! unchanged), `--pit-gamma` fixes the pit levels' HPR exponents instead (divisors `γv/g_j`,
//! capped at 1, per cloud) and `--gamma-scale` multiplies the automatic γv, to explore alternatives; the file
//! is then not written.
//!
//! For each mesh of [`pitsil_benches::accuracy::models`] and each view, runs
//! `pitsil_core::reduce` with `ReduceOptions::default()` (γv auto) and with
//! `ReduceOptions::paper()` (γv = −1e−5) on the cleaned vertices and on a seeded random quarter
//! of them, and reports the kept fraction (kept / input points), its relative change, and the
//! visible, pit and silhouette fractions. Targets: the default keeps 8–30% of the input on both
//! clouds and the kept fraction changes by less than 25% (relative). The markdown table goes to
//! stdout and replaces the `density_invariance` section of `benches/ACCURACY.md`.

use pitsil_benches::accuracy::{data_dir, models, replace_section, subsample, views};
use pitsil_benches::mesh::{load, Mesh};
use pitsil_benches::sampling::{noise_arg, sample_surface, Noise};
use pitsil_core::gamma::auto_gamma;
use pitsil_core::noise::noise_ratio;
use pitsil_core::progressive::preview_indices;
use pitsil_core::reduce::{job_gamma, CascadeJob};
use pitsil_core::{reduce, DVec3, GammaChoice, ReduceOptions, Reduction};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Seed of the quarter subsample.
const SEED: u64 = 2;

/// Kept-fraction range of the target.
const KEPT_RANGE: (f64, f64) = (0.08, 0.30);

/// Largest relative change of the kept fraction of the target.
const MAX_CHANGE: f64 = 0.25;

/// Fractions of one reduction: kept, visible, pits kept (level 1 set), silhouettes (level 1 set).
#[derive(Clone, Copy, Default)]
struct Fractions {
    kept: f64,
    visible: f64,
    pit1: f64,
    sil1: f64,
    gamma: f64,
}

/// Shape statistics of one reduction of the full mesh: how rim-like the silhouettes are and how
/// concave the pits are.
struct Shape {
    /// Median `|n·v|` (unit normal, unit direction to the viewpoint) over silhouette level 1.
    sil_facing: f64,
    /// Median `|n·v|` over `V`.
    vis_facing: f64,
    /// Fraction of pit level 1 on concave surface (umbrella along the outward normal > 0).
    pit_concave: f64,
    /// Fraction of `V` on concave surface.
    vis_concave: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn shape(mesh: &Mesh, normals: &[DVec3], umbrella: &[DVec3], c: DVec3, r: &Reduction) -> Shape {
    let facing = |i: usize| normals[i].dot((c - mesh.vertices[i]).normalize()).abs();
    let concave = |i: usize| (umbrella[i].dot(normals[i]) > 0.0) as u32 as f64;
    let vis: Vec<usize> = (0..mesh.vertices.len()).filter(|&i| r.visible[i]).collect();
    let sil: Vec<usize> = vis.iter().copied().filter(|&i| r.sil_level[i] == 1).collect();
    let pit: Vec<usize> = vis.iter().copied().filter(|&i| r.pit_level[i] == 1).collect();
    let mean = |s: &[usize]| s.iter().map(|&i| concave(i)).sum::<f64>() / s.len().max(1) as f64;
    Shape {
        sil_facing: median(sil.iter().map(|&i| facing(i)).collect()),
        vis_facing: median(vis.iter().map(|&i| facing(i)).collect()),
        pit_concave: mean(&pit),
        vis_concave: mean(&vis),
    }
}

fn fractions(points: &[DVec3], c: DVec3, o: &ReduceOptions) -> Option<(Fractions, Reduction)> {
    let r: Reduction = match reduce(points, c, o) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("  reduce failed: {e}");
            return None;
        }
    };
    let n = points.len() as f64;
    let f = Fractions {
        kept: r.selected_indices.len() as f64 / n,
        visible: r.visible_count() as f64 / n,
        pit1: r.pit_counts.first().copied().unwrap_or(0) as f64 / n,
        sil1: r.sil_counts.first().copied().unwrap_or(0) as f64 / n,
        gamma: r.gamma_v,
    };
    Some((f, r))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut only: Option<Vec<String>> = None;
    let mut write = true;
    let mut sil: Option<Vec<f64>> = None;
    let mut pit: Option<Vec<f64>> = None;
    let mut gamma_scale: Option<f64> = None;
    let mut pit_gamma: Option<Vec<f64>> = None;
    let mut pit_scale: Option<f64> = None;
    let mut noise = Noise::None;
    let mut points = 1_000_000usize;
    let mut factor = 16usize;
    let mut view_filter: Option<Vec<String>> = None;
    let list = |s: Option<&String>| -> Option<Vec<f64>> {
        s.map(|s| s.split(',').map(|x| x.parse().expect("a number")).collect())
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--models" => only = it.next().map(|s| s.split(',').map(str::to_string).collect()),
            "--no-write" => write = false,
            "--sil" => sil = list(it.next()),
            "--pit" => pit = list(it.next()),
            "--pit-gamma" => pit_gamma = list(it.next()),
            "--gamma-scale" => gamma_scale = it.next().and_then(|s| s.parse().ok()),
            "--pit-scale" => pit_scale = it.next().and_then(|s| s.parse().ok()),
            "--noise" => noise = noise_arg(it.next()),
            "--points" => points = it.next().and_then(|s| s.parse().ok()).expect("--points N"),
            "--factor" => factor = it.next().and_then(|s| s.parse().ok()).expect("--factor F"),
            "--views" => view_filter = it.next().map(|s| s.split(',').map(str::to_string).collect()),
            other => {
                eprintln!("unknown argument {other:?}");
                std::process::exit(2);
            }
        }
    }
    if sil.is_some() || pit.is_some() || gamma_scale.is_some() || pit_gamma.is_some() || pit_scale.is_some() {
        write = false;
    }
    let mut default = ReduceOptions::default();
    for (levels, divisors) in [(&mut default.sil_levels, &sil), (&mut default.pit_levels, &pit)] {
        if let Some(d) = divisors {
            for (l, &e) in levels.iter_mut().zip(d) {
                l.e = e;
            }
        }
    }
    let mut md = String::new();
    let section = if noise == Noise::None {
        "density_invariance"
    } else {
        let _ = writeln!(
            md,
            "## Density invariance on noisy scans\n\n\
             Command: `cargo run --release -p pitsil-benches --bin density_invariance -- --noise {}:{} --views front`\n\n\
             Each mesh sampled at {points} points uniformly by area (seed {SEED}), moved by Gaussian noise \
             (σ a fraction of the bounding-box diagonal, {}), against the {factor}x sparser preview \
             subsample of the same cloud (`progressive::preview_indices`). Columns as below; ρ is \
             `noise::noise_ratio` of each cloud; change = sparse / dense − 1. Targets: kept in 8–30% \
             on both, |change| < 25%.\n",
            if matches!(noise, Noise::Normal(_)) { "normal" } else { "iso" },
            noise.sigma(),
            noise.label()
        );
        "noisy_density_invariance"
    };
    if noise == Noise::None {
        let _ = writeln!(
        md,
        "## Density invariance of the default reduction\n\n\
         Command: `cargo run --release -p pitsil-benches --bin density_invariance`\n\n\
         `reduce` on each cleaned mesh's vertices and on a seeded random quarter (seed {SEED}), same \
         viewpoints as above. Kept = selected / input points. vis = `V`, pit1 / sil1 = the first pit / \
         silhouette level's set (before tones), all as fractions of the input. Shape checks on the full cloud (mesh normals): \
         median \\|n·v\\| (unit normal · unit direction to the viewpoint; 0 = grazing, 1 = facing) of \
         silhouette level 1 against all of `V`, and the fraction of pit level 1 on concave surface \
         (umbrella vector along the outward normal > 0) against all of `V`. Default = \
         `ReduceOptions::default()` (γv auto); paper = `ReduceOptions::paper()` (γv = −1e−5). Targets for \
         the default: kept in {:.0}–{:.0}% on both clouds, relative change < {:.0}%.\n",
        100.0 * KEPT_RANGE.0,
        100.0 * KEPT_RANGE.1,
        100.0 * MAX_CHANGE
    );
    }
    // The sparse cloud: a quarter of a clean mesh's vertices, or the preview subsample.
    let q = if noise == Noise::None {
        "¼".to_string()
    } else {
        format!("1/{factor}")
    };
    let _ = writeln!(
        md,
        "| model | view | ρ full / {q} | γv full | γv {q} | kept full | kept {q} | change | vis full / {q} | \
         pit1 full / {q} | sil1 full / {q} | target | paper kept full | paper kept {q} | paper change | \
         sil1 / V median \\|n·v\\| | pit1 / V concave |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|"
    );
    let (mut met, mut total, mut worst) = (0, 0, 0.0f64);
    let (mut kmin, mut kmax) = (f64::INFINITY, 0.0f64);
    for model in models() {
        if let Some(o) = &only {
            if !o.iter().any(|m| model.name.starts_with(m.as_str())) {
                continue;
            }
        }
        let mesh = match load(&data_dir().join(model.file)) {
            Ok(m) => m.cleaned().0,
            Err(e) => {
                eprintln!("skipping {}: {e}", model.name);
                continue;
            }
        };
        let normals = mesh.vertex_normals();
        let umbrella = mesh.umbrella();
        let (full, quarter) = if noise == Noise::None {
            let full = mesh.vertices.clone();
            let quarter = subsample(&full, 0.25, SEED);
            (full, quarter)
        } else {
            let full = sample_surface(&mesh, points, SEED, noise).points;
            let sparse = preview_indices(full.len(), factor, SEED)
                .iter()
                .map(|&i| full[i as usize])
                .collect();
            (full, sparse)
        };
        for (view, c) in views(&mesh.vertices) {
            if let Some(vf) = &view_filter {
                if !vf.iter().any(|v| v == view) {
                    continue;
                }
            }
            let p = ReduceOptions::paper();
            let variant = |pts: &[DVec3]| {
                let g = gamma_scale.unwrap_or(1.0) * auto_gamma(pts, c);
                let mut o = default.clone();
                if gamma_scale.is_some() || pit_gamma.is_some() || pit_scale.is_some() {
                    o.gamma_v = GammaChoice::Fixed(g);
                    let auto_pits: Vec<f64> = default
                        .pit_levels
                        .iter()
                        .map(|l| job_gamma(g, &default, CascadeJob::Pit(0)) * default.pit_levels[0].e / l.e)
                        .collect();
                    let pg = pit_gamma.clone().unwrap_or(auto_pits);
                    for (l, &gp) in o.pit_levels.iter_mut().zip(&pg) {
                        l.e = (g / (gp * pit_scale.unwrap_or(1.0))).min(1.0);
                    }
                }
                o
            };
            let d = variant(&full);
            let dq = variant(&quarter);
            let t = Instant::now();
            let a = fractions(&full, c, &d);
            let t_reduce = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let g = auto_gamma(&full, c);
            let t_gamma = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let rho = noise_ratio(&full);
            eprintln!(
                "  {} {view}: {} points, reduce {t_reduce:.3}s, auto_gamma {t_gamma:.3}s ({g:.2e}), noise_ratio {:.3}s ({rho:.3})",
                model.name,
                full.len(),
                t.elapsed().as_secs_f64()
            );
            let (Some(a), Some(b), Some(pa), Some(pb)) = (
                a,
                fractions(&quarter, c, &dq),
                fractions(&full, c, &p),
                fractions(&quarter, c, &p),
            ) else {
                continue;
            };
            let sh = if noise == Noise::None {
                shape(&mesh, &normals, &umbrella, c, &a.1)
            } else {
                Shape {
                    sil_facing: f64::NAN,
                    vis_facing: f64::NAN,
                    pit_concave: f64::NAN,
                    vis_concave: f64::NAN,
                }
            };
            let (a, b, pa, pb) = (a.0, b.0, pa.0, pb.0);
            let change = b.kept / a.kept - 1.0;
            let pchange = pb.kept / pa.kept - 1.0;
            let in_range = |k: f64| (KEPT_RANGE.0..=KEPT_RANGE.1).contains(&k);
            let ok = change.abs() < MAX_CHANGE && in_range(a.kept) && in_range(b.kept);
            total += 1;
            met += ok as usize;
            worst = worst.max(change.abs());
            kmin = kmin.min(a.kept).min(b.kept);
            kmax = kmax.max(a.kept).max(b.kept);
            let pct = |x: f64| format!("{:.1}%", 100.0 * x);
            let line = format!(
                "| {} | {view} | {:.3} / {:.3} | {:.2e} | {:.2e} | {} | {} | {:+.0}% | {} / {} | {} / {} | {} / {} | {} | {} | {} | {:+.0}% | {} | {} |",
                model.name,
                rho,
                noise_ratio(&quarter),
                a.gamma,
                b.gamma,
                pct(a.kept),
                pct(b.kept),
                100.0 * change,
                pct(a.visible),
                pct(b.visible),
                pct(a.pit1),
                pct(b.pit1),
                pct(a.sil1),
                pct(b.sil1),
                if ok { "met" } else { "MISSED" },
                pct(pa.kept),
                pct(pb.kept),
                100.0 * pchange,
                shape_cell(sh.sil_facing, sh.vis_facing, ""),
                shape_cell(100.0 * sh.pit_concave, 100.0 * sh.vis_concave, "%"),
            );
            eprintln!("{line}");
            let _ = writeln!(md, "{line}");
        }
    }
    let _ = writeln!(
        md,
        "\nDefault: target met on {met} of {total}; kept fraction {:.1}–{:.1}%; largest |change| {:.0}%.",
        100.0 * kmin,
        100.0 * kmax,
        100.0 * worst
    );
    println!("{md}");
    if write {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("ACCURACY.md");
        replace_section(&path, section, &md).expect("write ACCURACY.md");
        eprintln!("wrote {}", path.display());
    }
}

/// A shape-check cell `a / b` (`–` when the cloud has no mesh normals: noisy samples).
fn shape_cell(a: f64, b: f64, unit: &str) -> String {
    if a.is_nan() || b.is_nan() {
        "–".into()
    } else if unit.is_empty() {
        format!("{a:.2} / {b:.2}")
    } else {
        format!("{a:.0}{unit} / {b:.0}{unit}")
    }
}
