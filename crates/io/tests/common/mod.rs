//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The shared test data folder (`../../../shared/data` from this crate), or `None` after
/// printing a skip message when it is absent.
pub fn data_dir() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    if d.join("README.md").is_file() {
        Some(d)
    } else {
        println!("skipped: shared data missing at {}", d.display());
        None
    }
}

/// Positions equal, NaN equal to NaN.
pub fn same_positions(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(p, q)| (0..3).all(|k| p[k] == q[k] || (p[k].is_nan() && q[k].is_nan())))
}
