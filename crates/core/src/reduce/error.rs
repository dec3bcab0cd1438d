//! Why a reduction failed: a bad option (bad input), an operator's failure, or cancellation.

use crate::operators::OperatorError;
use std::fmt;

/// Why [`reduce`](crate::reduce()) failed.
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
