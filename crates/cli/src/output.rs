//! Output files: checked before any work starts, written to temporary files beside their final
//! names ([`pitsil_io::StagedFile`]) and renamed into place only when the whole command
//! succeeded ([`commit`]), never over an input file. Temporaries are removed on errors and on
//! Ctrl-C, so an interrupted or failed run leaves no output behind (and an existing output file
//! keeps its old content).

use crate::error::CliError;
use pitsil_io::StagedFile;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// What this run is writing.
struct State {
    /// Temporary files, each becoming its output path on [`commit`].
    staged: Vec<StagedFile>,
    /// Every output path announced by [`check_output`].
    outputs: Vec<PathBuf>,
}

static STATE: Mutex<State> = Mutex::new(State {
    staged: Vec::new(),
    outputs: Vec::new(),
});

fn state() -> MutexGuard<'static, State> {
    STATE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Ctrl-C removes every temporary file of this run, then exits with 130. It waits for a
/// [`commit`] in progress.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| {
        // Hold the lock until the process exits: nothing can stage or commit meanwhile.
        let mut st = state();
        st.staged.clear();
        eprintln!("pitsil: interrupted; no output written");
        std::process::exit(130);
    });
}

/// Removes the temporary files of unfinished writes (called on errors).
pub fn remove_temporaries() {
    state().staged.clear();
}

/// Renames every staged temporary into place, in the order they were written. Called once the
/// command succeeded.
pub fn commit() -> Result<(), CliError> {
    let staged = std::mem::take(&mut state().staged);
    for file in staged {
        let out = file.destination().to_path_buf();
        // On failure the remaining temporaries are removed when dropped.
        file.commit().map_err(|e| {
            CliError::Internal(format!(
                "{}: cannot move the finished file into place: {e}",
                out.display()
            ))
        })?;
    }
    Ok(())
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

fn folder_of(p: &Path) -> &Path {
    p.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// The absolute path `p` names (its folder resolved; the file itself need not exist).
fn resolved(p: &Path) -> Option<PathBuf> {
    Some(std::fs::canonicalize(folder_of(p)).ok()?.join(p.file_name()?))
}

/// Checks that `out` can be written: it names a file, its folder exists, it is not a folder, it
/// is not the input file and no other output of this run has the same path. Call before any
/// work starts.
pub fn check_output(out: &Path, input: &Path) -> Result<(), CliError> {
    if same_file(out, input) || (resolved(out).is_some() && resolved(out) == resolved(input)) {
        return Err(CliError::Bad(format!(
            "{}: refusing to write over the input file",
            out.display()
        )));
    }
    if out.is_dir() || out.file_name().is_none() {
        return Err(CliError::Bad(format!(
            "{}: is a directory, not an output file",
            out.display()
        )));
    }
    let parent = folder_of(out);
    if !parent.is_dir() {
        return Err(CliError::Bad(format!(
            "{}: the output folder {} does not exist",
            out.display(),
            parent.display()
        )));
    }
    let mut st = state();
    let me = resolved(out);
    if st.outputs.iter().any(|o| resolved(o) == me) {
        return Err(CliError::Bad(format!(
            "{}: given as two different outputs",
            out.display()
        )));
    }
    st.outputs.push(out.to_path_buf());
    Ok(())
}

/// Creates and registers the temporary file that becomes `out` on [`commit`].
fn create_staged(out: &Path) -> std::io::Result<(PathBuf, File)> {
    // Register and create under the lock, so Ctrl-C either sees the file or stops us first.
    let mut st = state();
    let (staged, file) = StagedFile::create(out)?;
    let tmp = staged.temporary().to_path_buf();
    st.staged.push(staged);
    Ok((tmp, file))
}

/// Drops (and so removes) the staged temporary `tmp`.
fn forget_staged(tmp: &Path) {
    state().staged.retain(|f| f.temporary() != tmp);
}

fn write_error(path: &Path, e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::NotFound || e.kind() == std::io::ErrorKind::PermissionDenied {
        CliError::Bad(format!("{}: cannot write: {e}", path.display()))
    } else {
        CliError::Internal(format!("{}: cannot write: {e}", path.display()))
    }
}

/// Writes a file through a staged temporary: `fill` writes into it; it becomes `path` on
/// [`commit`].
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let (tmp, f) = create_staged(path).map_err(|e| write_error(path, e))?;
    let result = (|| -> std::io::Result<()> {
        let mut w = BufWriter::with_capacity(1 << 20, f);
        fill(&mut w)?;
        // Flushed, not synced to disk: like the clouds the io crate writes (and cp), the
        // rename guards against partial output on errors and interrupts, not power loss.
        w.flush()
    })();
    if let Err(e) = result {
        forget_staged(&tmp);
        return Err(write_error(path, e));
    }
    Ok(())
}

/// Writes the selected records of `cloud` to `path` with `pitsil-io`, through a staged
/// temporary.
pub fn write_cloud(
    path: &Path,
    cloud: &pitsil_io::Cloud,
    selection: &[u32],
    extra: &[pitsil_io::ExtraColumn],
    opts: &pitsil_io::WriteOptions,
) -> Result<(), CliError> {
    let (tmp, f) = create_staged(path).map_err(|e| write_error(path, e))?;
    if let Err(e) = pitsil_io::write_to_file(f, path, cloud, selection, extra, opts) {
        forget_staged(&tmp);
        return Err(e.into());
    }
    Ok(())
}

/// Writes bytes (an encoded image or drawing) through a staged temporary.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// Writes indices, one per line.
pub fn write_indices(path: &Path, indices: &[u32]) -> Result<(), CliError> {
    // Formatted into one buffer, written at once.
    let mut text = Vec::with_capacity(indices.len() * 8);
    let mut buf = itoa_buf();
    for &i in indices {
        text.extend_from_slice(fmt_u32(&mut buf, i));
        text.push(b'\n');
    }
    write_atomic(path, |w| w.write_all(&text))
}

fn itoa_buf() -> [u8; 10] {
    [0; 10]
}

fn fmt_u32(buf: &mut [u8; 10], mut v: u32) -> &[u8] {
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    &buf[i..]
}
