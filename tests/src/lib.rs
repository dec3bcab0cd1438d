//! Helpers for the cross-crate tests: where the data is, and loading it.
//!
//! ```
//! let _ = pitsil_tests::repo_root();
//! ```

use pitsil_core::DVec3;
use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The shared data folder: `$PITSIL_DATA` when set, else `../shared/data` beside the
/// repository. When it is missing this prints `skipped: shared data missing at …` and returns
/// `None` (the test returns early), except under `CI=true`, where it panics with that path: a
/// CI run must not pass without the data it claims to test.
///
/// ```
/// if let Some(dir) = pitsil_tests::shared_data() {
///     assert!(dir.is_dir());
/// }
/// ```
pub fn shared_data() -> Option<PathBuf> {
    let p = std::env::var_os("PITSIL_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join("../shared/data"));
    if p.is_dir() {
        Some(p)
    } else if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "shared data missing at {} (CI=true: tests that need it fail)",
            p.display()
        );
    } else {
        eprintln!("skipped: shared data missing at {}", p.display());
        None
    }
}

/// The finite points of a file.
pub fn load_points(path: &Path) -> Vec<DVec3> {
    let cloud = pitsil_io::read(path, &pitsil_io::ReadOptions::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    cloud
        .positions
        .iter()
        .filter(|p| p.iter().all(|c| c.is_finite()))
        .map(|&p| DVec3::from_array(p))
        .collect()
}
