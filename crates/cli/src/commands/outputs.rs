//! What the commands share around their outputs: the checks before any work, the selection
//! written as `-o` and `--indices`, JSON on stdout, the image size.

use crate::args::OutputArgs;
use crate::error::CliError;
use crate::input::Loaded;
use crate::output::{check_output, write_cloud, write_indices};
use pitsil_core::DVec3;
use std::io::Write;
use std::path::Path;

pub(crate) fn check_outputs(input: &Path, outs: &[Option<&Path>], json: bool) -> Result<(), CliError> {
    if !json && outs.iter().all(|o| o.is_none()) {
        return Err(CliError::Bad(
            "nothing to write: give -o OUT and/or --indices OUT.txt (or --json for a summary)".into(),
        ));
    }
    for o in outs.iter().flatten() {
        check_output(o, input)?;
    }
    Ok(())
}

/// Checks up front that `-o` names a format pitsil can write.
pub(crate) fn check_cloud_format(out: &OutputArgs) -> Result<(), CliError> {
    let Some(p) = &out.output else { return Ok(()) };
    match pitsil_io::Format::from_path(p) {
        Some(f) if f.can_write() => Ok(()),
        Some(f) => Err(CliError::Bad(format!(
            "{}: cannot write {f}: output formats are ply, xyz, txt, csv, las and laz",
            p.display()
        ))),
        None => Err(CliError::Bad(format!(
            "{}: unknown output format: use an extension .ply, .xyz, .txt, .csv, .las or .laz",
            p.display()
        ))),
    }
}

pub(crate) fn write_selection(
    loaded: &Loaded,
    out: &OutputArgs,
    file_indices: &[u32],
) -> Result<(), CliError> {
    if let Some(p) = &out.indices {
        write_indices(p, file_indices)?;
    }
    if let Some(p) = &out.output {
        let opts = pitsil_io::WriteOptions {
            format: None,
            ascii: out.ascii,
        };
        write_cloud(p, &loaded.cloud, file_indices, &[], &opts)?;
    }
    Ok(())
}

pub(crate) fn json_point(p: DVec3) -> serde_json::Value {
    serde_json::json!([p.x, p.y, p.z])
}

pub(crate) fn print_json(v: &serde_json::Value) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{v}").map_err(|e| CliError::Internal(format!("cannot write to stdout: {e}")))
}

/// Largest image side `--size` accepts.
const MAX_SIZE: u32 = 16384;

pub(crate) fn check_size(size: u32) -> Result<(), CliError> {
    if !(1..=MAX_SIZE).contains(&size) {
        return Err(CliError::Bad(format!(
            "--size {size}: the image size must be 1 to {MAX_SIZE} pixels"
        )));
    }
    Ok(())
}
