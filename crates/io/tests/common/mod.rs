//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The shared test data folder (`$PITSIL_DATA` when set, else `../../../shared/data` from this
/// crate), or `None` after printing `skipped: shared data missing at …` when it is absent;
/// under `CI=true` a missing folder fails the test instead (a CI run must not pass without the
/// data it claims to test).
pub fn data_dir() -> Option<PathBuf> {
    let d = std::env::var_os("PITSIL_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"));
    if d.join("README.md").is_file() {
        Some(d)
    } else if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "shared data missing at {} (CI=true: tests that need it fail)",
            d.display()
        );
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
