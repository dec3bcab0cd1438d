//! HPR and TPO on small decoded sets against brute force on the images.
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_core::inversion::{invert_point, Inversion};
use pitsil_core::validate::is_extreme_brute_force;
use pitsil_core::{hpr, tpo, DVec3, HullError, OperatorError};
use pitsil_fuzz::{decode_points, pow2, Bytes};

const GAMMAS_HPR: [f64; 6] = [-0.5, -1e-3, -1e-5, -1.0, -2.0, -1e-9];
const GAMMAS_TPO: [f64; 5] = [0.5, 1e-3, 0.9, 1e-6, 0.999];

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let op = b.u8();
    let param = b.u8();
    // Centre: a lattice point times 2^e, or raw bits.
    let centre = if op & 0x80 != 0 {
        DVec3::new(b.f64_bits(), b.f64_bits(), b.f64_bits())
    } else {
        let e = (b.u8() as i8 as i32) / 8;
        DVec3::new(b.u8() as i8 as f64, b.u8() as i8 as f64, b.u8() as i8 as f64) * pow2(e)
    };
    let raw_param = op & 0x40 != 0;
    let pts = decode_points(&mut b, 4, 16).points;
    let (inv, result) = match op % 3 {
        0 => {
            let g = if raw_param {
                f64::from_bits(0xbf00_0000_0000_0000 | (param as u64) << 44)
            } else {
                GAMMAS_HPR[param as usize % 6]
            };
            let inv = Inversion::Exponential { gamma: g };
            (inv, hpr(&pts, centre, inv))
        }
        1 => {
            let r = [0.5, 1.0, 10.0, 1e3, 1e6, 1e-3][param as usize % 6];
            let inv = Inversion::SphericalFlip { radius: r };
            (inv, hpr(&pts, centre, inv))
        }
        _ => {
            let g = if raw_param {
                f64::from_bits(0x3f00_0000_0000_0000 | (param as u64) << 44)
            } else {
                GAMMAS_TPO[param as usize % 5]
            };
            let inv = Inversion::Exponential { gamma: g };
            (inv, tpo(&pts, centre, g))
        }
    };
    match result {
        Ok(v) => {
            let mut imgs: Vec<DVec3> = pts.iter().map(|&p| invert_point(p, centre, inv)).collect();
            imgs.push(DVec3::ZERO);
            // Outside the exact range of the f64 predicates the brute force runs on the images
            // scaled by a power of two (exact, keeps extremeness), when their dynamic range
            // allows; otherwise there is no oracle.
            if !pitsil_fuzz::in_exact_range(&imgs) {
                match pitsil_fuzz::scaled_into_exact_range(&imgs) {
                    Some(s) => imgs = s,
                    None => return,
                }
            }
            // Finding 10 (fixed; fuzz_regressions.rs, hpr_images_of_mixed_magnitude_miss_a_vertex):
            // images spanning more than 2^250 in magnitude could lose a vertex; they are
            // compared with the brute force like any other.
            let brute: Vec<u32> = (0..pts.len())
                .filter(|&i| pts[i] != centre && is_extreme_brute_force(&imgs, i))
                .map(|i| i as u32)
                .collect();
            assert_eq!(
                v, brute,
                "{inv:?} centre {centre:?}\npoints {pts:?}\nimages {imgs:?}"
            );
        }
        Err(OperatorError::NonFiniteViewpoint) => assert!(!centre.is_finite()),
        Err(OperatorError::BadParameter(m)) => panic!("valid parameter {inv:?} rejected: {m}"),
        Err(OperatorError::Hull(HullError::NonFinite { index })) => {
            assert!(centre.is_finite());
            // Finding 8 (fixed; fuzz_regressions.rs, robust_norm_of_subnormal_vector_is_finite):
            // `robust_norm` of a vector whose largest component is subnormal was NaN, so the
            // image was NaN and finite input gave NonFinite.
            assert!(
                index < pts.len() && !pts[index].is_finite(),
                "NonFinite at {index} for finite input {pts:?}, {inv:?} centre {centre:?}"
            );
        }
        Err(OperatorError::ImageOutOfRange { index }) => {
            // Finding 14 (fixed; fuzz_regressions.rs, hpr_image_overflow_is_named): an image that
            // overflows is named as such (it was reported as a non-finite input point).
            assert!(index < pts.len() && pts[index].is_finite());
            assert!(
                !invert_point(pts[index], centre, inv).is_finite(),
                "{inv:?} {pts:?}"
            );
        }
        Err(OperatorError::Hull(HullError::Internal(m))) => panic!("internal hull failure: {m}"),
        Err(OperatorError::Hull(_)) => assert!(centre.is_finite()),
    }
});
