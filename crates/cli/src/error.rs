//! The CLI's error type: a failure, split by whose fault it is (exit code 2 or 1).

use std::fmt;

/// A failure, split by whose fault it is.
#[derive(Debug)]
pub enum CliError {
    /// Bad input, bad arguments or an unusable output path (exit code 2).
    Bad(String),
    /// A bug or an environment failure such as a full disk (exit code 1).
    Internal(String),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Bad(m) => write!(f, "{m}"),
            CliError::Internal(m) => write!(f, "internal error: {m}"),
        }
    }
}

impl From<pitsil_io::IoError> for CliError {
    fn from(e: pitsil_io::IoError) -> Self {
        if e.is_bad_input() {
            CliError::Bad(e.to_string())
        } else {
            CliError::Internal(e.to_string())
        }
    }
}

impl CliError {
    /// The exit code of this failure: 2 for bad input or usage, 1 for internal failures.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Bad(_) => 2,
            CliError::Internal(_) => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes() {
        assert_eq!(CliError::Bad("x".into()).exit_code(), 2);
        assert_eq!(CliError::Internal("x".into()).exit_code(), 1);
        assert_eq!(
            CliError::Internal("disk full".into()).to_string(),
            "internal error: disk full"
        );
        let io_bad =
            pitsil_io::read(std::path::Path::new("/nonexistent/x.ply"), &Default::default()).unwrap_err();
        assert!(matches!(CliError::from(io_bad), CliError::Bad(_)));
    }
}
