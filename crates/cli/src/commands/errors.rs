//! The core's errors as CLI errors, naming the input file (and, for hull failures on
//! coordinates out of the exact tests' range, what to do).

use crate::error::CliError;
use crate::input;
use pitsil_core::hull::HullError;
use pitsil_core::operators::OperatorError;
use pitsil_core::{DVec3, ReduceError};
use std::path::Path;

/// A hint for hull failures on coordinates outside the range where the exact predicates work
/// (their products of three coordinate differences overflow or underflow f64).
fn range_hint(points: &[DVec3]) -> String {
    let (lo, hi) = input::bbox(points);
    let big = lo.abs().max(hi.abs()).max_element();
    let extent = (hi - lo).max_element();
    if big > 1e100 {
        format!(
            " (coordinates reach {big:e}: the exact geometric tests need magnitudes below about 1e100; rescale the cloud)"
        )
    } else if extent > 0.0 && extent < 1e-100 {
        format!(
            " (the cloud spans only {extent:e}: the exact geometric tests need extents above about 1e-100; rescale the cloud)"
        )
    } else {
        String::new()
    }
}

pub(crate) fn hull_error(input: &Path, e: HullError, points: &[DVec3]) -> CliError {
    match e {
        HullError::Internal(_) => CliError::Internal(format!("{}: {e}", input.display())),
        _ => CliError::Bad(format!("{}: {e}{}", input.display(), range_hint(points))),
    }
}

pub(crate) fn operator_error(input: &Path, e: OperatorError, points: &[DVec3]) -> CliError {
    match e {
        OperatorError::Hull(h) => hull_error(input, h, points),
        OperatorError::BadParameter(m) => CliError::Bad(m),
        OperatorError::ImageOutOfRange { index } => CliError::Bad(format!(
            "{}: {}",
            input.display(),
            OperatorError::ImageOutOfRange { index }
        )),
        OperatorError::NonFiniteViewpoint => {
            CliError::Bad(format!("{}: the viewpoint is not finite", input.display()))
        }
    }
}

pub(crate) fn reduce_error(input: &Path, e: ReduceError, points: &[DVec3]) -> CliError {
    match e {
        ReduceError::BadOption(m) => CliError::Bad(m),
        ReduceError::Operator(o) => operator_error(input, o, points),
        ReduceError::Cancelled => CliError::Internal("the reduction was cancelled".into()),
    }
}
