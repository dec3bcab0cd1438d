//! Output files: checked before any work starts, written to a temporary file and renamed
//! into place, never over an input file; temporaries are removed on errors and on Ctrl-C.

use crate::app::CliError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static OUTPUTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Ctrl-C removes every temporary file we are writing (and the temporaries `pitsil-io` writes
/// next to the announced outputs), then exits with 130.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| {
        remove_temporaries();
        eprintln!("pitsil: interrupted; no output written");
        std::process::exit(130);
    });
}

/// Removes the temporary files of unfinished writes.
pub fn remove_temporaries() {
    if let Ok(list) = TEMPORARIES.lock() {
        for p in list.iter() {
            let _ = std::fs::remove_file(p);
        }
    }
    // Temporaries of pitsil-io's writer sit next to the output with a `.tmp` marker in the name.
    if let Ok(outs) = OUTPUTS.lock() {
        for out in outs.iter() {
            let (Some(dir), Some(name)) = (out.parent(), out.file_name()) else {
                continue;
            };
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            let name = name.to_string_lossy().to_string();
            if let Ok(rd) = std::fs::read_dir(dir) {
                for e in rd.flatten() {
                    let n = e.file_name().to_string_lossy().to_string();
                    if n != name && n.contains(&name) && n.contains("tmp") {
                        let _ = std::fs::remove_file(e.path());
                    }
                }
            }
        }
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Checks that `out` can be written: its folder exists, it is not a folder, and it is not
/// the input file. Call before any work starts.
pub fn check_output(out: &Path, input: &Path) -> Result<(), CliError> {
    if same_file(out, input) {
        return Err(CliError::Bad(format!(
            "{}: refusing to write over the input file",
            out.display()
        )));
    }
    if out.is_dir() {
        return Err(CliError::Bad(format!(
            "{}: is a directory, not an output file",
            out.display()
        )));
    }
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(CliError::Bad(format!(
            "{}: the output folder {} does not exist",
            out.display(),
            parent.display()
        )));
    }
    if let Ok(mut v) = OUTPUTS.lock() {
        v.push(out.to_path_buf());
    }
    Ok(())
}

/// Writes a text file atomically: `fill` writes into a temporary file beside `path`, which is
/// renamed over `path` only when everything succeeded.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.pitsil-tmp-{}", std::process::id()));
    if let Ok(mut v) = TEMPORARIES.lock() {
        v.push(tmp.clone());
    }
    let fail = |e: std::io::Error| CliError::Internal(format!("{}: cannot write: {e}", path.display()));
    let result = (|| -> std::io::Result<()> {
        let f = File::create(&tmp)?;
        let mut w = BufWriter::with_capacity(1 << 20, f);
        fill(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(
            if e.kind() == std::io::ErrorKind::NotFound || e.kind() == std::io::ErrorKind::PermissionDenied {
                CliError::Bad(format!("{}: cannot write: {e}", path.display()))
            } else {
                fail(e)
            },
        );
    }
    Ok(())
}

/// Writes indices, one per line.
pub fn write_indices(path: &Path, indices: &[u32]) -> Result<(), CliError> {
    write_atomic(path, |w| {
        let mut buf = itoa_buf();
        for &i in indices {
            w.write_all(fmt_u32(&mut buf, i))?;
            w.write_all(b"\n")?;
        }
        Ok(())
    })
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
