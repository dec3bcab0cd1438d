//! Cancellation of work that is no longer wanted (a view the camera has already left).
//!
//! A [`CancelToken`] is a shared flag: clones share it, [`CancelToken::cancel`] sets it from any
//! thread, and long computations that were handed a clone check it at safe points and return a
//! `Cancelled` error instead of a result.
//!
//! ```
//! use pitsil_core::cancel::CancelToken;
//! let token = CancelToken::new();
//! let seen_by_worker = token.clone();
//! assert!(!seen_by_worker.is_cancelled());
//! token.cancel();
//! assert!(seen_by_worker.is_cancelled());
//! ```

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A flag shared by every clone: set once with [`cancel`](Self::cancel), read with
/// [`is_cancelled`](Self::is_cancelled).
///
/// ```
/// use pitsil_core::cancel::CancelToken;
/// let token = CancelToken::default();
/// std::thread::scope(|s| {
///     let worker = token.clone();
///     s.spawn(move || worker.cancel());
/// });
/// assert!(token.is_cancelled());
/// ```
#[derive(Clone, Debug, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token that is not cancelled.
    ///
    /// ```
    /// assert!(!pitsil_core::cancel::CancelToken::new().is_cancelled());
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks every holder of a clone to stop.
    ///
    /// ```
    /// let t = pitsil_core::cancel::CancelToken::new();
    /// t.cancel();
    /// assert!(t.is_cancelled());
    /// ```
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`cancel`](Self::cancel) was called on this token or a clone of it.
    ///
    /// ```
    /// let t = pitsil_core::cancel::CancelToken::new();
    /// assert!(!t.clone().is_cancelled());
    /// ```
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}
