//! The reduction against a slow reference built from the operators.

mod common;

use common::Rng;
use pitsil_core::cancel::CancelToken;
use pitsil_core::progressive::{preview_indices, reduce_preview};
use pitsil_core::reduce::{cascade_jobs, combine, reduce_with, run_job, visible_mask, CloudReducer, Control};
use pitsil_core::{
    hpr, operators::OperatorContext, rng::uniform, tpo, DVec3, GammaChoice, Inversion, Level, ReduceOptions,
};
use std::time::{Duration, Instant};

fn bumpy_sphere(n: usize, seed: u64) -> Vec<DVec3> {
    let mut r = Rng(seed);
    (0..n)
        .map(|_| {
            let u = r.unit();
            u * (1.0 + 0.08 * (5.0 * u.x).sin() * (4.0 * u.y).cos())
        })
        .collect()
}

struct Expected {
    visible: Vec<bool>,
    pit: Vec<u8>,
    sil: Vec<u8>,
    selected: Vec<bool>,
}

fn reference(points: &[DVec3], c: DVec3, o: &ReduceOptions, g: f64) -> Expected {
    let n = points.len();
    let v: Vec<bool> = if o.range {
        vec![true; n]
    } else {
        let set = hpr(points, c, Inversion::Exponential { gamma: g }).unwrap();
        (0..n as u32).map(|i| set.contains(&i)).collect()
    };
    let vi: Vec<usize> = (0..n).filter(|&i| v[i]).collect();
    let vp: Vec<DVec3> = vi.iter().map(|&i| points[i]).collect();
    let mut pit = vec![0u8; n];
    let mut sil = vec![0u8; n];
    let mut sel = vec![false; n];
    for (j, l) in o.pit_levels.iter().enumerate() {
        // Paper Eq. 5 for a fixed γv; with the automatic γv, −3e−3 at e = 0.01 scaled by
        // 0.01/e, or 1.5·γv where that is the stronger (more negative).
        let gp = match o.gamma_v {
            GammaChoice::Fixed(_) => g / l.e,
            GammaChoice::Auto => {
                let fixed = -3e-3 * (0.01 / l.e);
                if 1.5 * g < fixed {
                    1.5 * g
                } else {
                    fixed
                }
            }
        };
        let keep = hpr(points, c, Inversion::Exponential { gamma: gp }).unwrap();
        for &i in &vi {
            if !keep.contains(&(i as u32)) {
                if pit[i] == 0 {
                    pit[i] = j as u8 + 1;
                }
                sel[i] |= uniform(o.seed, i as u64) <= l.tone;
            }
        }
    }
    for (j, l) in o.sil_levels.iter().enumerate() {
        let keep: Vec<usize> = if o.range {
            tpo(points, c, -g / l.e)
                .unwrap()
                .iter()
                .map(|&k| k as usize)
                .collect()
        } else {
            tpo(&vp, c, -g / l.e)
                .unwrap()
                .iter()
                .map(|&k| vi[k as usize])
                .collect()
        };
        for &i in &vi {
            if !keep.contains(&i) {
                if sil[i] == 0 {
                    sil[i] = j as u8 + 1;
                }
                sel[i] |= uniform(o.seed, i as u64) <= l.tone;
            }
        }
    }
    Expected {
        visible: v,
        pit,
        sil,
        selected: sel,
    }
}

fn check(points: &[DVec3], c: DVec3, o: &ReduceOptions) {
    let r = pitsil_core::reduce(points, c, o).unwrap();
    let g = r.gamma_v;
    let e = reference(points, c, o, g);
    assert_eq!(r.visible, e.visible);
    assert_eq!(r.pit_level, e.pit);
    assert_eq!(r.sil_level, e.sil);
    assert_eq!(r.selected, e.selected);
    let idx: Vec<u32> = (0..points.len() as u32)
        .filter(|&i| e.selected[i as usize])
        .collect();
    assert_eq!(r.selected_indices, idx);
}

#[test]
fn labels_match_the_slow_reference() {
    let pts = bumpy_sphere(1500, 3);
    let c = DVec3::new(0.2, 0.1, 4.0);
    check(
        &pts,
        c,
        &ReduceOptions::default()
            .with_gamma_v(GammaChoice::Fixed(-1e-3))
            .with_seed(9),
    );
    check(&pts, c, &ReduceOptions::paper().with_seed(1));
    check(&pts, c, &ReduceOptions::default());
}

#[test]
fn range_mode_matches_the_reference() {
    // A height field seen from above: one scan from one sensor.
    let mut r = Rng(4);
    let pts: Vec<DVec3> = (0..1500)
        .map(|_| {
            let (x, y) = (r.f64() * 2.0 - 1.0, r.f64() * 2.0 - 1.0);
            DVec3::new(x, y, 0.2 * (3.0 * x).sin() * (2.0 * y).cos())
        })
        .collect();
    let o = ReduceOptions::default()
        .with_range(true)
        .with_gamma_v(GammaChoice::Fixed(-1e-3));
    check(&pts, DVec3::new(0.0, 0.0, 3.0), &o);
}

#[test]
fn levels_need_not_be_nested() {
    let pts = bumpy_sphere(1200, 8);
    let c = DVec3::new(0.0, 0.0, 4.0);
    // Out-of-order divisors and tones.
    let o = ReduceOptions::default()
        .with_gamma_v(GammaChoice::Fixed(-2e-3))
        .with_pit_levels(vec![
            Level::new(0.002, 0.3),
            Level::new(0.05, 1.0),
            Level::new(0.01, 0.0),
        ])
        .with_sil_levels(vec![Level::new(0.1, 0.2), Level::new(0.9, 1.0)]);
    check(&pts, c, &o);
}

#[test]
fn same_seed_same_selection_other_seed_other_selection() {
    let pts = bumpy_sphere(3000, 2);
    let c = DVec3::new(0.0, 1.0, 4.0);
    let o = ReduceOptions::default().with_gamma_v(GammaChoice::Fixed(-1e-3));
    let a = pitsil_core::reduce(&pts, c, &o.clone().with_seed(5)).unwrap();
    let b = pitsil_core::reduce(&pts, c, &o.clone().with_seed(5)).unwrap();
    let d = pitsil_core::reduce(&pts, c, &o.clone().with_seed(6)).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.selected_indices, d.selected_indices);
}

#[test]
fn parallel_equals_sequential_and_the_pieces_equal_the_whole() {
    // Large enough that the per-point work (direction keys, log-distances, the combination) is
    // split into index ranges on the pool too, not only the hulls.
    let pts = bumpy_sphere(80_000, 5);
    let c = DVec3::new(1.0, 0.5, 3.0);
    let o = ReduceOptions::default().with_seed(3);
    let par = pitsil_core::reduce(&pts, c, &o.clone().with_parallel(true)).unwrap();
    let seq = pitsil_core::reduce(&pts, c, &o.clone().with_parallel(false)).unwrap();
    assert_eq!(par, seq);
    // The per-level pieces used by the web demo's workers give the same result.
    assert_eq!(from_pieces(&pts, c, par.gamma_v, &o), par);
}

/// The reduction put together from its pieces as the web demo's workers compute them: V, each
/// job's hull set ([`run_job`]), then [`combine`].
fn from_pieces(pts: &[DVec3], c: DVec3, g: f64, o: &ReduceOptions) -> pitsil_core::Reduction {
    let mut ctx = OperatorContext::new();
    let v = visible_mask(&mut ctx, pts, c, g, o).unwrap();
    let sets: Vec<Vec<u32>> = cascade_jobs(o)
        .into_iter()
        .map(|j| run_job(&mut ctx, pts, c, g, &v, o, j).unwrap())
        .collect();
    combine(o, g, v, &sets)
}

#[test]
fn the_pieces_equal_the_whole_on_a_noisy_cloud() {
    // Radial noise well above the spacing, so the automatic pit exponents are capped
    // (gamma::noise_aware_options): the pieces must apply the same cap as `reduce`.
    let mut r = Rng(17);
    let pts: Vec<DVec3> = bumpy_sphere(30_000, 9)
        .into_iter()
        .map(|p| p * (1.0 + 0.02 * (r.unit().x + r.unit().y + r.unit().z)))
        .collect();
    let c = DVec3::new(0.5, 0.5, 3.0);
    let o = ReduceOptions::default().with_seed(2);
    let whole = pitsil_core::reduce(&pts, c, &o).unwrap();
    let g = whole.gamma_v;
    assert_ne!(
        pitsil_core::gamma::noise_aware_options(&pts, &o, g),
        o,
        "the test cloud must be noisy enough for the cap"
    );
    assert_eq!(from_pieces(&pts, c, g, &o), whole);
    // V is the hull varied by the γ field, which differs from plain HPR with γv here: the
    // pieces must vary it the same way.
    let field = pitsil_core::reduce::visible_field(&pts, c, &o, || pitsil_core::noise::NoiseScale::of(&pts));
    assert!(field.is_some());
    let plain = pitsil_core::hpr(&pts, c, pitsil_core::Inversion::Exponential { gamma: g }).unwrap();
    let v: Vec<u32> = (0..pts.len() as u32)
        .filter(|&i| whole.visible[i as usize])
        .collect();
    assert_ne!(v, plain, "the field must change V on the test cloud");
}

#[test]
fn options_are_validated() {
    let bad = [
        ReduceOptions::default().with_gamma_v(GammaChoice::Fixed(0.1)),
        ReduceOptions::default().with_pit_levels(vec![Level::new(0.0, 1.0)]),
        ReduceOptions::default().with_pit_levels(vec![Level::new(0.5, 1.5)]),
        ReduceOptions::default().with_sil_levels(vec![Level::new(1.5, 1.0)]),
        ReduceOptions::default().with_sil_levels(vec![Level::new(0.5, -0.1)]),
    ];
    for o in bad {
        assert!(matches!(
            pitsil_core::reduce(&[DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE], DVec3::splat(3.0), &o),
            Err(pitsil_core::ReduceError::BadOption(_))
        ));
    }
}

#[test]
fn a_cancelled_reduction_stops_promptly_and_an_uncancelled_one_is_unchanged() {
    let pts = bumpy_sphere(400_000, 11);
    let (c, o) = (DVec3::new(0.3, 0.2, 4.0), ReduceOptions::paper());
    let t = Instant::now();
    let full = pitsil_core::reduce(&pts, c, &o).unwrap();
    let full_time = t.elapsed();
    // Not cancelled: the same result.
    let token = CancelToken::new();
    let control = Control {
        cancel: Some(&token),
        ..Control::default()
    };
    assert_eq!(reduce_with(&pts, c, &o, &control).unwrap(), full);
    // Cancelled while the hulls run: it returns Cancelled well before a full run would end.
    let wait = full_time / 10;
    let (r, stopped_after) = std::thread::scope(|s| {
        let canceller = s.spawn(|| {
            std::thread::sleep(wait);
            token.cancel();
            Instant::now()
        });
        let r = reduce_with(&pts, c, &o, &control);
        let end = Instant::now();
        (r, end.saturating_duration_since(canceller.join().unwrap()))
    });
    assert_eq!(r, Err(pitsil_core::ReduceError::Cancelled));
    println!("full run {full_time:?}; cancelled after {wait:?}, stopped {stopped_after:?} later");
    assert!(
        stopped_after < full_time / 3 + Duration::from_millis(20),
        "stopped {stopped_after:?} after the cancel; a full run takes {full_time:?}"
    );
    // Already cancelled: no hull runs at all.
    let hulls = std::sync::atomic::AtomicUsize::new(0);
    let counted = Control {
        on_hull: &|| {
            hulls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        },
        cancel: Some(&token),
    };
    assert_eq!(
        reduce_with(&pts, c, &o, &counted),
        Err(pitsil_core::ReduceError::Cancelled)
    );
    assert_eq!(hulls.load(std::sync::atomic::Ordering::Relaxed), 0);
}

#[test]
fn a_reducer_gives_reduce_from_every_viewpoint() {
    // With exact duplicates and a point at one of the viewpoints.
    let mut pts = bumpy_sphere(6000, 12);
    pts.extend_from_within(100..400);
    let eye = DVec3::new(0.0, 0.5, 4.0);
    pts.push(eye);
    let o = ReduceOptions::default().with_seed(2);
    let mut reducer = CloudReducer::new(&pts);
    for k in 0..4 {
        let a = (k as f64 * 2.0).to_radians();
        let c = DVec3::new(4.0 * a.sin(), 0.5, 4.0 * a.cos());
        let r = reducer.reduce(c, &o).unwrap();
        assert_eq!(r, pitsil_core::reduce(&pts, c, &o).unwrap());
        assert!(!r.selected[pts.len() - 1] || k > 0);
        // Duplicates share their representative's labels.
        for i in 100..400 {
            assert_eq!(r.pit_level[i], r.pit_level[6000 + i - 100]);
            assert_eq!(r.sil_level[i], r.sil_level[6000 + i - 100]);
        }
        check(&pts, c, &o.clone().with_gamma_v(GammaChoice::Fixed(r.gamma_v)));
    }
}

#[test]
fn a_reducer_gives_reduce_preview_between_reductions_and_after_a_new_seed_or_factor() {
    let mut pts = bumpy_sphere(20_000, 5);
    pts.extend_from_within(100..400);
    let owned = CloudReducer::from_vec(pts.clone());
    let mut reducers = [CloudReducer::new(&pts), owned];
    for reducer in &mut reducers {
        for (k, (seed, factor)) in [(2, 16), (2, 16), (3, 16), (3, 4), (3, 1), (3, 16)]
            .into_iter()
            .enumerate()
        {
            let a = (k as f64 * 2.0).to_radians();
            let c = DVec3::new(4.0 * a.sin(), 0.5, 4.0 * a.cos());
            let o = ReduceOptions::default().with_seed(seed);
            let preview = reducer.preview(c, &o, factor).unwrap();
            assert_eq!(preview, reduce_preview(&pts, c, &o, factor).unwrap());
            assert_eq!(preview.subsample.len(), pts.len().div_ceil(factor));
            // The full reduction in between is unchanged by the preview's reducer.
            assert_eq!(
                reducer.reduce(c, &o).unwrap(),
                pitsil_core::reduce(&pts, c, &o).unwrap()
            );
        }
    }
}

#[test]
fn a_reducer_preview_names_the_full_cloud_index_of_a_bad_point() {
    let mut pts = bumpy_sphere(4000, 5);
    let sub = preview_indices(pts.len(), 4, 0);
    pts[sub[10] as usize].y = f64::INFINITY;
    let o = ReduceOptions::default();
    let e = CloudReducer::new(&pts)
        .preview(DVec3::splat(9.0), &o, 4)
        .unwrap_err();
    assert_eq!(e, reduce_preview(&pts, DVec3::splat(9.0), &o, 4).unwrap_err());
    assert_eq!(
        e,
        pitsil_core::ReduceError::Operator(pitsil_core::operators::OperatorError::Hull(
            pitsil_core::HullError::NonFinite {
                index: sub[10] as usize
            }
        ))
    );
    let bad_eye = CloudReducer::new(&pts[..0]).preview(DVec3::NAN, &o, 4);
    assert!(bad_eye.is_err());
}
