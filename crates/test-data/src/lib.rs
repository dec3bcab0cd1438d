//! Where the tests of every pitsil crate find the shared real data (`../shared/data` beside the
//! repository, see its README for formats and licences).
//!
//! ```
//! if let Some(dir) = pitsil_test_data::shared_data() {
//!     assert!(dir.join("README.md").is_file());
//! }
//! ```

use std::path::{Path, PathBuf};

/// The shared data folder: `$PITSIL_DATA` when set, else `../shared/data` beside the
/// repository. When it is missing (no `README.md` there) this prints `skipped: shared data
/// missing at …` and returns `None` (the test returns early), except under `CI=true`, where it
/// panics with that path: a CI run must not pass without the data it claims to test.
///
/// ```
/// let dir = pitsil_test_data::shared_data();
/// assert!(dir.is_none_or(|d| d.is_dir()));
/// ```
pub fn shared_data() -> Option<PathBuf> {
    let p = std::env::var_os("PITSIL_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"));
    if p.join("README.md").is_file() {
        Some(p)
    } else if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "shared data missing at {} (CI=true: tests that need it fail)",
            p.display()
        );
    } else {
        println!("skipped: shared data missing at {}", p.display());
        None
    }
}
