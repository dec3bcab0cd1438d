//! Entry point of the binary: parse arguments, run a command, map errors to exit codes
//! (2: bad input or usage, 1: internal failure).

use crate::args::{Cli, Command};
use crate::commands;
use clap::Parser;
use std::process::ExitCode;

/// Runs the command line in `std::env::args_os()` and returns the process exit code.
///
/// ```no_run
/// // The whole of the `pitsil` binary's main.rs:
/// fn main() -> std::process::ExitCode {
///     pitsil::app::main()
/// }
/// ```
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
        Command::Turntable(a) => commands::turntable(a),
    };
    // Outputs are staged in temporaries and only moved into place once everything succeeded.
    let result = result.and_then(|()| crate::output::commit());
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            crate::output::remove_temporaries();
            eprintln!("pitsil: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
