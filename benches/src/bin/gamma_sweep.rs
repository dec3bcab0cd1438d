//! Dense γ sweep of HPR visibility accuracy: the F1 curves behind the auto-γ constant.
//!
//! ```text
//! cargo run --release -p pitsil-benches --bin gamma_sweep -- [--models a,b] [--fraction F] > sweep.csv
//! ```
//!
//! For every model and view of [`pitsil_benches::accuracy`], prints CSV rows
//! `model,view,n,auto_gamma,gamma,precision,recall,f1` for 17 log-spaced γ from −1e−6 to −1e−2
//! (4 per decade) and for the automatic γ. `--fraction F` first keeps a seeded random fraction
//! `F` of the vertices (the ground truth is computed on the full mesh and restricted to them).

use pitsil_benches::accuracy::{cleaned_models, dense_gamma_grid, subsample_indices, views, Scores};
use pitsil_benches::raycast::{ground_truth, Bvh};
use pitsil_core::gamma::auto_gamma;
use pitsil_core::{hpr, Inversion};
use rayon::prelude::*;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut only: Option<Vec<String>> = None;
    let mut fraction = 1.0;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--models" => only = it.next().map(|s| s.split(',').map(str::to_string).collect()),
            "--fraction" => fraction = it.next().and_then(|s| s.parse().ok()).expect("--fraction F"),
            other => {
                eprintln!("unknown argument {other:?}");
                std::process::exit(2);
            }
        }
    }
    println!("model,view,n,auto_gamma,gamma,precision,recall,f1");
    for (model, mesh) in cleaned_models(only.as_deref()) {
        let bvh = Bvh::new(&mesh);
        let keep = subsample_indices(mesh.vertices.len(), fraction, 1);
        let points: Vec<_> = keep.iter().map(|&i| mesh.vertices[i]).collect();
        for (view, c) in views(&mesh.vertices) {
            let gt_all = ground_truth(&mesh, &bvh, c);
            let gt: Vec<bool> = keep.iter().map(|&i| gt_all[i]).collect();
            let g_auto = auto_gamma(&points, c);
            let mut gammas = dense_gamma_grid();
            gammas.push(g_auto);
            let rows: Vec<String> = gammas
                .par_iter()
                .map(|&g| {
                    let s = hpr(&points, c, Inversion::Exponential { gamma: g })
                        .map(|v| Scores::of(&v, &gt))
                        .unwrap_or_default();
                    format!(
                        "{},{view},{},{g_auto:.4e},{g:.4e},{:.4},{:.4},{:.4}",
                        model.name,
                        points.len(),
                        s.precision,
                        s.recall,
                        s.f1
                    )
                })
                .collect();
            for r in rows {
                println!("{r}");
            }
            eprintln!("{} {view} done", model.name);
        }
    }
}
