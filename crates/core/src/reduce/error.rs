//! Why a reduction failed: a bad option (bad input), an operator's failure, or cancellation.

use crate::operators::OperatorError;
use std::fmt;

/// Why [`reduce`](crate::reduce()) failed.
///
/// ```
/// use pitsil_core::{reduce, DVec3, Level, ReduceError, ReduceOptions};
/// let pts = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let bad = ReduceOptions::default().with_pit_levels(vec![Level::new(2.0, 1.0)]);
/// assert!(matches!(reduce(&pts, DVec3::splat(3.0), &bad), Err(ReduceError::BadOption(_))));
/// let nan = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(f64::NAN)];
/// let e = reduce(&nan, DVec3::splat(3.0), &ReduceOptions::default());
/// assert!(matches!(e, Err(ReduceError::Operator(_))), "{e:?}");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum ReduceError {
    /// An option is out of range (bad input).
    BadOption(String),
    /// An operator failed (degenerate or non-finite input, or an internal hull failure).
    Operator(OperatorError),
    /// The [`CancelToken`](crate::cancel::CancelToken) of the [`Control`](super::Control) was cancelled: the view is no longer wanted.
    Cancelled,
}

impl fmt::Display for ReduceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReduceError::BadOption(m) => write!(f, "{m}"),
            ReduceError::Operator(e) => write!(f, "{e}"),
            ReduceError::Cancelled => write!(f, "cancelled"),
        }
    }
}

impl std::error::Error for ReduceError {}

impl From<OperatorError> for ReduceError {
    fn from(e: OperatorError) -> Self {
        ReduceError::Operator(e)
    }
}
