//! Helpers shared by the integration tests.
#![allow(dead_code)]

/// Positions equal, NaN equal to NaN.
pub fn same_positions(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(p, q)| (0..3).all(|k| p[k] == q[k] || (p[k].is_nan() && q[k].is_nan())))
}
