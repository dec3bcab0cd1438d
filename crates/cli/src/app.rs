//! Entry point of the binary: parse arguments, run a command, map errors to exit codes
//! (2: bad input or usage, 1: internal failure).

use crate::args::{Cli, Command};
use crate::commands;
use clap::Parser;
use std::fmt;
use std::process::ExitCode;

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

/// Runs the command line in `std::env::args_os()` and returns the process exit code.
pub fn main() -> ExitCode {
    crate::output::install_interrupt_handler();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = e.exit_code();
            let _ = e.print();
            return ExitCode::from(code.clamp(0, 255) as u8);
        }
    };
    let result = match cli.command {
        Command::Hull(a) => commands::hull(a),
        Command::Visible(a) => commands::visible(a),
        Command::Occluding(a) => commands::occluding(a),
        Command::Reduce(a) => commands::reduce(a),
        Command::Render(a) => commands::render(a),
        Command::Info(a) => commands::info(a),
    };
    // Outputs are staged in temporaries and only moved into place once everything succeeded.
    let result = result.and_then(|()| crate::output::commit());
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            crate::output::remove_temporaries();
            eprintln!("pitsil: error: {e}");
            ExitCode::from(exit_code(&e))
        }
    }
}

/// The exit code of a failure: 2 for bad input or usage, 1 for internal failures.
fn exit_code(e: &CliError) -> u8 {
    match e {
        CliError::Bad(_) => 2,
        CliError::Internal(_) => 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes() {
        assert_eq!(exit_code(&CliError::Bad("x".into())), 2);
        assert_eq!(exit_code(&CliError::Internal("x".into())), 1);
        assert_eq!(
            CliError::Internal("disk full".into()).to_string(),
            "internal error: disk full"
        );
        let io_bad =
            pitsil_io::read(std::path::Path::new("/nonexistent/x.ply"), &Default::default()).unwrap_err();
        assert!(matches!(CliError::from(io_bad), CliError::Bad(_)));
    }
}
