//! `pitsil info`.

use crate::args::InfoArgs;
use crate::error::CliError;
use std::io::Write;

/// `pitsil info`.
pub fn info(a: InfoArgs) -> Result<(), CliError> {
    let opts = pitsil_io::ReadOptions {
        format: match &a.input.format {
            Some(n) => Some(
                pitsil_io::Format::from_name(n)
                    .ok_or_else(|| CliError::Bad(format!("--format {n}: unknown format")))?,
            ),
            None => None,
        },
        bin_columns: a.input.bin_columns,
    };
    let cloud = pitsil_io::read(&a.input.input, &opts)?;
    let info = cloud.info();
    let mut out = std::io::stdout().lock();
    let r = if a.json {
        writeln!(out, "{}", info.to_json())
    } else {
        write!(out, "{info}")
    };
    r.map_err(|e| CliError::Internal(format!("cannot write to stdout: {e}")))
}
