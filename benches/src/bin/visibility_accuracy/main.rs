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
//!
//! `--extended` runs the 78 viewpoints of [`pitsil_benches::accuracy::extended_views`] instead,
//! against the best of the dense γ grid; `--csv FILE` writes one row per case (the sampling
//! measurements, and with `--full-grid` the F1 on all points and on the thin points and the number
//! of points kept at every grid value), `--fraction F` runs on a seeded random subsample.
//!
//! The standard views are in [`standard`], the extended ones in [`extended`]; both also score the
//! thin parts ([`pitsil_benches::thickness`]) on their own.

mod extended;
mod standard;

use pitsil_benches::accuracy::centre_and_diagonal;
use pitsil_benches::mesh::Mesh;
use pitsil_benches::raycast::Bvh;
use pitsil_benches::sampling::{noise_arg, Noise, SurfaceSample};
use pitsil_benches::thickness::{thin_samples, thin_vertices, THIN_FRACTION};
use std::path::PathBuf;

/// Largest F1 shortfall of auto below the best fixed γ that still meets the target.
const TARGET: f64 = 0.02;

/// Views with fewer visible thin points than this are left out of the thin-part scores.
const MIN_THIN_VISIBLE: usize = 50;

/// Cases counted against the target, how many met it, and the worst gap (auto − best).
struct Tally {
    met: usize,
    counted: usize,
    worst: f64,
}

impl Default for Tally {
    fn default() -> Self {
        Tally {
            met: 0,
            counted: 0,
            worst: f64::INFINITY,
        }
    }
}

impl Tally {
    /// Counts a case whose automatic γ is `gap` F1 from the best; whether it meets the target.
    fn add(&mut self, gap: f64) -> bool {
        let ok = gap >= -TARGET;
        self.met += ok as usize;
        self.counted += 1;
        self.worst = self.worst.min(gap);
        ok
    }
}

/// The command line (see the module docs).
struct Args {
    only: Option<Vec<String>>,
    write: bool,
    dump: Option<PathBuf>,
    noise: Noise,
    points: usize,
    extended: bool,
    csv: Option<PathBuf>,
    full_grid: bool,
    fraction: f64,
}

fn main() {
    let args = parse_args();
    if let Some(d) = &args.dump {
        std::fs::create_dir_all(d).expect("create dump dir");
    }
    if args.extended {
        extended::run(&args);
    } else {
        standard::run(&args);
    }
}

fn parse_args() -> Args {
    let mut a = Args {
        only: None,
        write: true,
        dump: None,
        noise: Noise::None,
        points: 1_000_000,
        extended: false,
        csv: None,
        full_grid: false,
        fraction: 1.0,
    };
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let mut it = argv.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--models" => a.only = it.next().map(|s| s.split(',').map(str::to_string).collect()),
            "--no-write" => a.write = false,
            "--dump" => a.dump = it.next().map(PathBuf::from),
            "--noise" => a.noise = noise_arg(it.next()),
            "--points" => a.points = it.next().and_then(|s| s.parse().ok()).expect("--points N"),
            "--extended" => a.extended = true,
            "--csv" => a.csv = it.next().map(PathBuf::from),
            "--full-grid" => a.full_grid = true,
            "--fraction" => a.fraction = it.next().and_then(|s| s.parse().ok()).expect("--fraction F"),
            other => {
                eprintln!("unknown argument {other:?}");
                std::process::exit(2);
            }
        }
    }
    a
}

/// The thin points of a cloud: `mesh`'s vertices, or `sample`'s points when given.
fn thin_mask(mesh: &Mesh, bvh: &Bvh, sample: Option<&SurfaceSample>) -> Vec<bool> {
    let vertices = thin_vertices(mesh, bvh, centre_and_diagonal(&mesh.vertices).1);
    match sample {
        Some(s) => thin_samples(mesh, s, &vertices),
        None => vertices,
    }
}

/// The automatic γv of `points` seen from `c` and the visible set `reduce` takes with it
/// ([`pitsil_core::reduce::auto_visible_with`]; empty if the hull fails).
fn auto_visible(
    points: &[pitsil_core::DVec3],
    c: pitsil_core::DVec3,
    noise: &pitsil_core::noise::NoiseScale,
) -> (f64, Vec<u32>) {
    pitsil_core::reduce::auto_visible_with(points, c, noise)
        .unwrap_or_else(|_| (pitsil_core::gamma::auto_gamma_with(points, c, noise), Vec::new()))
}

/// What the thin-part tables count.
fn thin_points_note() -> String {
    format!(
        "Thin points: mesh vertices whose thickness (the distance along the inward normal to the \
         first triangle met) is below {THIN_FRACTION} × the diagonal, or samples whose source \
         triangle has two such corners: arms, legs, ears, trunks, horns, handles, walls around \
         holes. F1 over the thin points only, for the views with at least {MIN_THIN_VISIBLE} \
         visible thin points."
    )
}
