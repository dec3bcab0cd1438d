//! The `pitsil` binary: everything lives in the library side (`pitsil::app`).
use std::process::ExitCode;

fn main() -> ExitCode {
    pitsil::app::main()
}
