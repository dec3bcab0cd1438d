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

/// The shared data folder (see [`pitsil_test_data::shared_data`]).
///
/// ```
/// let _ = pitsil_tests::shared_data();
/// ```
pub use pitsil_test_data::shared_data;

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
