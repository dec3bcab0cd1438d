//! The error type of every reader and writer.

use std::fmt;
use std::path::{Path, PathBuf};

/// An error from reading or writing a point-cloud file.
///
/// Its `Display` reads `PATH: problem`, followed by `(line N)` or `(byte offset N)` when the place
/// in the file is known. [`IoError::is_bad_input`] tells a problem with the input (malformed,
/// truncated or unknown file, missing coordinates, missing file, ...) from an internal failure
/// (an I/O error while writing, a bug, ...).
///
/// ```
/// use pitsil_io::{read_bytes, Format, ReadOptions};
/// use std::path::Path;
/// let e = read_bytes(Path::new("scan.xyz"), b"0 0 0\n1 x 2\n", Format::Xyz, &ReadOptions::default()).unwrap_err();
/// assert!(e.is_bad_input());
/// assert_eq!(e.line(), Some(2));
/// assert!(e.to_string().starts_with("scan.xyz: "), "{e}");
/// ```
#[derive(Debug, Clone)]
pub struct IoError {
    path: PathBuf,
    message: String,
    line: Option<usize>,
    offset: Option<u64>,
    bad_input: bool,
}

impl IoError {
    /// The file this error is about.
    ///
    /// ```
    /// use pitsil_io::{read_bytes, Format, ReadOptions};
    /// use std::path::Path;
    /// let err = read_bytes(Path::new("scan.xyz"), b"0 0 0\n1 x 2\n", Format::Xyz, &ReadOptions::default()).unwrap_err();
    /// assert_eq!(err.path(), Path::new("scan.xyz"));
    /// ```
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// True when the input (or the arguments) is at fault: malformed, truncated or unknown file,
    /// missing coordinates, no such file, a folder given as a file, ...
    ///
    /// ```
    /// use pitsil_io::{read_bytes, Format, ReadOptions};
    /// use std::path::Path;
    /// let err = read_bytes(Path::new("scan.xyz"), b"0 0 0\n1 x 2\n", Format::Xyz, &ReadOptions::default()).unwrap_err();
    /// assert!(err.is_bad_input());
    /// ```
    pub fn is_bad_input(&self) -> bool {
        self.bad_input
    }

    /// The problem, without the path and position.
    ///
    /// ```
    /// use pitsil_io::{read_bytes, Format, ReadOptions};
    /// use std::path::Path;
    /// let err = read_bytes(Path::new("scan.xyz"), b"0 0 0\n1 x 2\n", Format::Xyz, &ReadOptions::default()).unwrap_err();
    /// assert!(!err.message().contains("scan.xyz"), "{}", err.message());
    /// ```
    pub fn message(&self) -> &str {
        &self.message
    }

    /// The 1-based line of a text file where the problem is, when known.
    ///
    /// ```
    /// use pitsil_io::{read_bytes, Format, ReadOptions};
    /// use std::path::Path;
    /// let err = read_bytes(Path::new("scan.xyz"), b"0 0 0\n1 x 2\n", Format::Xyz, &ReadOptions::default()).unwrap_err();
    /// assert_eq!(err.line(), Some(2));
    /// ```
    pub fn line(&self) -> Option<usize> {
        self.line
    }

    /// The byte offset in the (decompressed) file where the problem is, when known.
    ///
    /// ```
    /// use pitsil_io::{read_bytes, Format, ReadOptions};
    /// use std::path::Path;
    /// let err = read_bytes(Path::new("scan.xyz"), b"0 0 0\n1 x 2\n", Format::Xyz, &ReadOptions::default()).unwrap_err();
    /// assert_eq!(err.byte_offset(), None); // a text file's errors give the line
    /// let pcd = b"VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n\0\0\0\0";
    /// let cut = read_bytes(Path::new("cut.pcd"), pcd, Format::Pcd, &ReadOptions::default()).unwrap_err();
    /// assert_eq!(cut.byte_offset(), Some(pcd.len() as u64));
    /// ```
    pub fn byte_offset(&self) -> Option<u64> {
        self.offset
    }

    pub(crate) fn bad(path: &Path, message: impl Into<String>) -> IoError {
        IoError {
            path: path.to_path_buf(),
            message: message.into(),
            line: None,
            offset: None,
            bad_input: true,
        }
    }

    pub(crate) fn internal(path: &Path, message: impl Into<String>) -> IoError {
        IoError {
            bad_input: false,
            ..IoError::bad(path, message)
        }
    }

    pub(crate) fn from_fail(path: &Path, fail: Fail) -> IoError {
        IoError {
            path: path.to_path_buf(),
            message: fail.message,
            line: fail.line,
            offset: fail.offset,
            bad_input: fail.bad_input,
        }
    }

    /// An error from opening or reading an input file.
    pub(crate) fn from_read_io(path: &Path, err: &std::io::Error) -> IoError {
        use std::io::ErrorKind;
        let bad = matches!(
            err.kind(),
            ErrorKind::NotFound
                | ErrorKind::PermissionDenied
                | ErrorKind::InvalidData
                | ErrorKind::InvalidInput
                | ErrorKind::UnexpectedEof
        ) || err.raw_os_error() == Some(21); // EISDIR
        let message = match err.kind() {
            ErrorKind::NotFound => "no such file".to_string(),
            _ => format!("cannot read: {err}"),
        };
        IoError {
            bad_input: bad,
            ..IoError::bad(path, message)
        }
    }
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)?;
        if let Some(line) = self.line {
            write!(f, " (line {line})")?;
        } else if let Some(offset) = self.offset {
            write!(f, " (byte offset {offset})")?;
        }
        Ok(())
    }
}

impl std::error::Error for IoError {}

/// A parse failure without a path; turned into an [`IoError`] at the top.
#[derive(Debug, Clone)]
pub(crate) struct Fail {
    pub(crate) message: String,
    pub(crate) line: Option<usize>,
    pub(crate) offset: Option<u64>,
    pub(crate) bad_input: bool,
}

impl Fail {
    /// Bad input, place unknown.
    pub(crate) fn bad(message: impl Into<String>) -> Fail {
        Fail {
            message: message.into(),
            line: None,
            offset: None,
            bad_input: true,
        }
    }

    /// Bad input at a 1-based line.
    pub(crate) fn at_line(line: usize, message: impl Into<String>) -> Fail {
        Fail {
            line: Some(line),
            ..Fail::bad(message)
        }
    }

    /// Bad input at a byte offset.
    pub(crate) fn at_offset(offset: usize, message: impl Into<String>) -> Fail {
        Fail {
            offset: Some(offset as u64),
            ..Fail::bad(message)
        }
    }

    /// Internal failure.
    #[allow(dead_code)]
    pub(crate) fn internal(message: impl Into<String>) -> Fail {
        Fail {
            bad_input: false,
            ..Fail::bad(message)
        }
    }
}

/// Result of the parsers.
pub(crate) type PResult<T> = Result<T, Fail>;
