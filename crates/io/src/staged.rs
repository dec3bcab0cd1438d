//! Writing a file through a temporary beside it that is renamed into place: a failed or
//! interrupted write leaves no partial file at the destination (and an existing file there
//! keeps its old content). The one home of this pattern for the io crate and the CLI.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A temporary file that becomes `destination` on [`StagedFile::commit`] and is removed when
/// dropped uncommitted.
///
/// The temporary sits in the destination's folder (so the rename is atomic) and is named
/// `.{name}.tmp-{pid}-{counter}{.ext}`: hidden, unique within the process, and keeping the
/// destination's extension for writers that pick a format from the name.
///
/// ```
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let dest = dir.path().join("out.txt");
/// let (staged, mut file) = pitsil_io::StagedFile::create(&dest).unwrap();
/// file.write_all(b"hello\n").unwrap();
/// drop(file);
/// assert!(!dest.exists());
/// staged.commit().unwrap();
/// assert_eq!(std::fs::read_to_string(&dest).unwrap(), "hello\n");
/// ```
#[derive(Debug)]
pub struct StagedFile {
    temporary: PathBuf,
    destination: PathBuf,
    committed: bool,
}

impl StagedFile {
    /// Creates the temporary for `destination` and opens it for writing.
    ///
    /// ```
    /// use std::io::Write;
    /// let dir = tempfile::tempdir().unwrap();
    /// let dest = dir.path().join("out.txt");
    /// let (staged, mut file) = pitsil_io::StagedFile::create(&dest).unwrap();
    /// file.write_all(b"1 2 3\n").unwrap();
    /// assert!(staged.temporary().exists() && !dest.exists());
    /// ```
    pub fn create(destination: &Path) -> std::io::Result<(StagedFile, File)> {
        let temporary = temporary_name(destination);
        let file = File::create(&temporary)?;
        Ok((
            StagedFile {
                temporary,
                destination: destination.to_path_buf(),
                committed: false,
            },
            file,
        ))
    }

    /// The temporary file's path.
    ///
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let (staged, _f) = pitsil_io::StagedFile::create(&dir.path().join("a.ply")).unwrap();
    /// let name = staged.temporary().file_name().unwrap().to_string_lossy().into_owned();
    /// assert!(name.starts_with(".a.ply.tmp-") && name.ends_with(".ply"));
    /// ```
    pub fn temporary(&self) -> &Path {
        &self.temporary
    }

    /// The path the temporary becomes on [`StagedFile::commit`].
    ///
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let dest = dir.path().join("a.ply");
    /// let (staged, _f) = pitsil_io::StagedFile::create(&dest).unwrap();
    /// assert_eq!(staged.destination(), dest);
    /// ```
    pub fn destination(&self) -> &Path {
        &self.destination
    }

    /// Renames the temporary into place (the temporary is removed if that fails).
    ///
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let dest = dir.path().join("a.txt");
    /// let (staged, _f) = pitsil_io::StagedFile::create(&dest).unwrap();
    /// staged.commit().unwrap();
    /// assert!(dest.exists());
    /// ```
    pub fn commit(mut self) -> std::io::Result<()> {
        let r = std::fs::rename(&self.temporary, &self.destination);
        self.committed = r.is_ok();
        r
    }
}

impl Drop for StagedFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

/// `.{name}.tmp-{pid}-{counter}{.ext}` beside `destination`.
fn temporary_name(destination: &Path) -> PathBuf {
    let name = destination
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let ext = destination
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    destination.with_file_name(format!(
        ".{name}.tmp-{}-{}{ext}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropped_uncommitted_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("x.csv");
        std::fs::write(&dest, "old").unwrap();
        let (staged, file) = StagedFile::create(&dest).unwrap();
        let tmp = staged.temporary().to_path_buf();
        assert!(tmp.exists());
        drop(file);
        drop(staged);
        assert!(!tmp.exists());
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "old");
        let (a, _) = StagedFile::create(&dest).unwrap();
        let (b, _) = StagedFile::create(&dest).unwrap();
        assert_ne!(a.temporary(), b.temporary());
    }
}
