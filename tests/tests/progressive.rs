//! Progressive reduction on the shared models: a preview of a 1/16 subsample keeps a fraction
//! of its points within 25% of the fraction the full reduction keeps, from the default view and
//! two others, with the default options. The TSDF fragment `open3d_frag_115.ply` is the case
//! that needs the preview's pit levels to read the full cloud's noise
//! (`gamma::subsample_pit_boost`): its full reduction's pits are mostly relief of 1–4 spacings,
//! which a 1/16 subsample reads only with exponents about 6 times stronger.

use pitsil_core::progressive::reduce_preview;
use pitsil_core::{DVec3, ReduceOptions};

/// The generic (not range) shared models.
const MODELS: [&str; 6] = [
    "stanford_bun_zipper.ply",
    "cyberware_horse.ply",
    "stanford_dragon_vrip_res2.ply.gz",
    "open3d_frag_115.ply",
    "libe57_bunnyDouble.e57",
    "pmp_armadillo_low.xyz",
];

/// `--view AZ,EL,1.5` of the CLI: around the bounding-box centre at 1.5 diagonals, azimuth 0 and
/// elevation 0 looking from +Z, azimuth 90 from +X, elevation 90 from +Y.
fn view(points: &[DVec3], azimuth: f64, elevation: f64) -> DVec3 {
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let (a, e) = (azimuth.to_radians(), elevation.to_radians());
    let dir = DVec3::new(a.sin() * e.cos(), e.sin(), a.cos() * e.cos());
    (lo + hi) * 0.5 + dir * 1.5 * (hi - lo).length()
}

#[test]
fn a_sixteenth_preview_keeps_about_the_full_fraction() {
    let Some(data) = pitsil_tests::shared_data() else {
        return;
    };
    let o = ReduceOptions::default();
    let mut misses = Vec::new();
    for model in MODELS {
        let pts = pitsil_tests::load_points(&data.join(model));
        for (az, el) in [(0.0, 0.0), (90.0, 0.0), (210.0, 35.0)] {
            let eye = view(&pts, az, el);
            let full = pitsil_core::reduce(&pts, eye, &o).unwrap();
            let full_fraction = full.selected_indices.len() as f64 / pts.len() as f64;
            let preview = reduce_preview(&pts, eye, &o, 16).unwrap();
            assert_eq!(preview.subsample.len(), pts.len().div_ceil(16));
            let ratio = preview.kept_fraction() / full_fraction;
            let sub: Vec<DVec3> = preview.subsample.iter().map(|&i| pts[i as usize]).collect();
            println!(
                "  γv full {:.3e} sub {:.3e}, ρ full {:.3} sub {:.3}, vis {}/{} pits {:?}/{:?} sils {:?}/{:?}",
                full.gamma_v,
                preview.reduction.gamma_v,
                pitsil_core::noise::noise_ratio(&pts),
                pitsil_core::noise::noise_ratio(&sub),
                full.visible_count() as f64 / pts.len() as f64,
                preview.reduction.visible_count() as f64 / sub.len() as f64,
                full.pit_kept,
                preview.reduction.pit_kept,
                full.sil_kept,
                preview.reduction.sil_kept,
            );
            println!(
                "{model} view {az},{el}: full keeps {:.4} of {} points, the 1/16 preview {:.4} of {} (ratio {ratio:.3})",
                full_fraction,
                pts.len(),
                preview.kept_fraction(),
                preview.subsample.len()
            );
            if (ratio - 1.0).abs() > 0.25 {
                misses.push(format!("{model} view {az},{el}: ratio {ratio:.3}"));
            }
        }
    }
    assert!(misses.is_empty(), "previews off by more than 25%: {misses:?}");
}
