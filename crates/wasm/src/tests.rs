//! Tests of the bindings through their Rust-side (`try_*`) entry points.

use crate::cloud::{chunks, split_sets};
use crate::*;
use pitsil_core::reduce as core_reduce;
use pitsil_core::{DVec3, Level};

fn bumpy_sphere(n: usize) -> Vec<DVec3> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 2.399963;
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt() * (1.0 + 0.05 * (7.0 * t).sin());
            DVec3::new(r * t.cos(), r * t.sin(), z)
        })
        .collect()
}

/// [`bumpy_sphere`] with each point scaled by `1 + amplitude·(u1 + u2 + u3 − 1.5)`, three
/// seeded uniform draws per point (radial noise of at most 1.5·`amplitude`).
fn noisy_bumpy_sphere(n: usize, amplitude: f64, seed: u64) -> Vec<DVec3> {
    let u = |i: usize| pitsil_core::rng::uniform(seed, i as u64);
    bumpy_sphere(n)
        .into_iter()
        .enumerate()
        .map(|(i, p)| p * (1.0 + amplitude * (u(3 * i) + u(3 * i + 1) + u(3 * i + 2) - 1.5)))
        .collect()
}

#[test]
fn levels_need_one_tone_each() {
    let mut o = Options::new();
    assert!(o.try_set_pit_levels(&[0.1, 0.2], &[1.0]).is_err());
    assert_eq!(o.pit_e().len(), o.core().pit_levels.len());
    assert_eq!(o.sil_tones().len(), o.core().sil_levels.len());
    assert_eq!(o.gamma_v(), None);
    o.try_set_sil_levels(&[0.5], &[1.0]).unwrap();
    assert_eq!(o.sil_e(), vec![0.5]);
    assert_eq!(o.core().sil_levels, vec![Level::new(0.5, 1.0)]);
    assert!(!o.core().parallel);
}

#[test]
fn interleaved_length_checked() {
    assert!(chunks(&[1.0f64, 2.0]).is_err());
    let p = chunks(&[1.0f32, 2.0, 3.0]).unwrap();
    assert_eq!(p, vec![DVec3::new(1.0, 2.0, 3.0)]);
}

#[test]
fn combine_checks_shapes() {
    let o = Options::new();
    let c = Cloud::from_points(bumpy_sphere(2));
    assert!(split_sets(&[0], &[0; 6]).unwrap_err().contains("add up to 0"));
    assert_eq!(
        split_sets(&[4, 5, 6], &[1, 0, 2]).unwrap(),
        vec![vec![4], vec![], vec![5, 6]]
    );
    let e = c.try_combine(&o, -1e-5, &[0, 1], &[vec![0]]).unwrap_err();
    assert!(e.contains("1 job sets given"), "{e}");
    let e = c.try_combine(&o, -1e-5, &[0, 2], &vec![vec![]; 6]).unwrap_err();
    assert!(e.contains("index 2"), "{e}");
    let r = c.try_combine(&o, -1e-5, &[0, 1], &vec![vec![]; 6]).unwrap();
    assert_eq!(r.core().visible, vec![true, true]);
}

#[test]
fn bad_job_index() {
    let o = Options::new();
    let mut c = Cloud::from_points(bumpy_sphere(10));
    let e = c.try_job_set(DVec3::splat(5.0), -1e-5, &[], &o, 6).unwrap_err();
    assert!(e.contains("6 jobs"), "{e}");
    let e = c
        .try_job_set(DVec3::splat(5.0), -1e-5, &[3, 10], &o, 3)
        .unwrap_err();
    assert!(e.contains("index 10"), "{e}");
    let e = c.try_job_set(DVec3::NAN, -1e-5, &[], &o, 0).unwrap_err();
    assert!(e.contains("viewpoint"), "{e}");
    let mut bad = bumpy_sphere(10);
    bad[7].y = f64::INFINITY;
    let e = Cloud::from_points(bad)
        .try_visible_set(DVec3::splat(5.0), -1e-5, &o)
        .unwrap_err();
    assert!(e.contains('7'), "{e}");
}

#[test]
fn reads_like_the_cli() {
    let ply = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0.1 2 3\n4 5 nan\n";
    let c = try_read_cloud("a.ply", ply).unwrap();
    assert_eq!(c.positions[0], [0.1f32 as f64, 2.0, 3.0]);
    assert!(c.positions[1][2].is_nan());
    let e = try_read_cloud("a.xyz", b"1 2\n").unwrap_err();
    assert!(e.contains("a.xyz"), "{e}");
    assert!(try_read_cloud("a.las", b"x").is_err());
    assert!(try_read_cloud("a.foo", b"x").unwrap_err().contains("unknown"));
}

#[test]
fn visible_chooses_the_inversion_like_the_cli() {
    let mut c = Cloud::from_points(bumpy_sphere(500));
    let vp = DVec3::new(0.0, 0.0, 4.0);
    let auto = c.try_visible(vp, None, None).unwrap();
    let g = pitsil_core::gamma::auto_gamma(c.points(), vp);
    assert_eq!(auto, c.try_visible(vp, Some(g), None).unwrap());
    // The far hemisphere is hidden.
    assert!(auto.len() > 50 && auto.len() < 400, "{}", auto.len());
    assert!(auto.iter().all(|&i| c.points()[i as usize].z > -0.2));
    let flip = c.try_visible(vp, None, Some(100.0)).unwrap();
    assert!(!flip.is_empty() && flip.len() < 500);
    let e = c.try_visible(vp, Some(g), Some(1.0)).unwrap_err();
    assert!(e.contains("not both"), "{e}");
    assert!(c.try_visible(vp, Some(0.5), None).is_err());
}

#[test]
fn loaded_cloud_drops_non_finite_records_like_the_cli() {
    let xyz = b"1 2 3\n4 nan 6\n7 8 9\ninf 0 0\n";
    let c = LoadedCloud {
        inner: try_read_cloud("a.xyz", xyz).unwrap(),
    };
    assert_eq!(c.length(), 4);
    assert_eq!(c.file_indices(), vec![0, 2]);
    assert_eq!(c.finite_positions(), vec![1.0, 2.0, 3.0, 7.0, 8.0, 9.0]);
}

/// The split pipeline (what the workers run) equals the one-call reduction, with each job
/// in a cloud of its own (as in another worker) or all in one, for automatic and fixed γv,
/// for a noisy cloud (whose pit levels the noise ratio weakens) and in range mode.
#[test]
fn split_equals_reduce() {
    let clean = bumpy_sphere(3000);
    let noisy = noisy_bumpy_sphere(30_000, 0.02, 3);
    let vp = DVec3::new(0.3, 0.2, 5.0);
    let mut fixed = Options::new();
    fixed.set_gamma_v(Some(-1e-4));
    let mut range = Options::new();
    range.set_range(true);
    let mut noisy_differs = false;
    for (pts, mut o) in [
        (&clean, Options::new()),
        (&noisy, Options::new()),
        (&clean, fixed),
        (&clean, range),
    ] {
        o.set_seed(11);
        let mut c = Cloud::from_points(pts.clone());
        let whole = c.try_reduce(vp, &o).unwrap();
        let g = core_reduce::resolve_gamma(c.points(), vp, o.core());
        let v = c.try_visible_set(vp, g, &o).unwrap();
        let mut sets = Vec::new();
        for k in 0..job_count(&o) {
            let set = c.try_job_set(vp, g, &v, &o, k).unwrap();
            // In another worker, half of them given the noise measured here.
            let mut other = Cloud::from_points(pts.clone());
            if k % 2 == 0 {
                other.set_noise(&c.noise_scale()).unwrap();
            }
            assert_eq!(other.try_job_set(vp, g, &v, &o, k).unwrap(), set);
            assert!(set.windows(2).all(|w| w[0] < w[1]));
            sets.push(set);
        }
        let split = c.try_combine(&o, g, &v, &sets).unwrap();
        assert_eq!(split.core(), whole.core());
        assert!(!whole.core().selected_indices.is_empty());
        let labels = whole.labels();
        for &i in &whole.core().selected_indices {
            assert_ne!(labels[i as usize] & LABEL_SELECTED, 0);
        }
        let aware = pitsil_core::gamma::noise_aware_options(pts, o.core(), g);
        noisy_differs |= aware != *o.core();
    }
    assert!(noisy_differs, "the noisy cloud should weaken the pit levels");
}

#[test]
fn a_subsample_given_its_cloud_reduces_as_the_core_preview() {
    // A noisy bumpy sphere: the noise does not grow with the spacing, so the preview's pit
    // levels read the full cloud's noise.
    let full = noisy_bumpy_sphere(40_000, 0.01, 5);
    let vp = DVec3::new(0.3, 0.2, 5.0);
    let mut o = Options::new();
    o.set_seed(4);
    let core_preview = pitsil_core::progressive::reduce_preview(&full, vp, o.core(), 16).unwrap();
    let sub: Vec<DVec3> = core_preview.subsample.iter().map(|&i| full[i as usize]).collect();
    let [ratio, coarse] = Cloud::from_points(full.clone()).noise_scale()[..] else {
        panic!("two numbers")
    };
    let alone = Cloud::from_points(sub.clone()).try_reduce(vp, &o).unwrap();
    o.set_subsample_of(ratio, coarse, full.len() as f64 / sub.len() as f64);
    let mut c = Cloud::from_points(sub);
    let whole = c.try_reduce(vp, &o).unwrap();
    assert_eq!(whole.core(), &core_preview.reduction);
    assert_ne!(whole.core().selected_indices, alone.core().selected_indices);
    // The split pipeline of the pool's workers reads it too.
    let g = core_reduce::resolve_gamma(c.points(), vp, o.core());
    let v = c.try_visible_set(vp, g, &o).unwrap();
    let sets: Vec<Vec<u32>> = (0..job_count(&o))
        .map(|k| c.try_job_set(vp, g, &v, &o, k).unwrap())
        .collect();
    assert_eq!(c.try_combine(&o, g, &v, &sets).unwrap().core(), whole.core());
    // A factor below 1 is refused.
    o.set_subsample_of(ratio, coarse, 0.5);
    let e = c.try_reduce(vp, &o).unwrap_err();
    assert!(e.contains("factor of at least 1"), "{e}");
}
