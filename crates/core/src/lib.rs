//! `pitsil-core`: exact 3D convex hulls and the view-dependent point-set operators of
//! Katz & Tal, "Improving the Visual Comprehension of Point Sets" (CVPR 2013).
//!
//! The crate is pure computation: no file I/O and no printing.
//!
//! * [`hull`]: exact convex hulls (randomized incremental, or quickhull) with exact orientation signs ([`predicates`]),
//!   checked by one shared validator ([`validate`]).
//! * [`inversion`]: the exponential inversion `F_γ(p) = p‖p‖^(γ−1)` and Katz 2007 spherical
//!   flipping.
//! * [`operators`]: hidden point removal (HPR) and target point occlusion (TPO).
//! * [`mod@reduce`]: pits, silhouettes and the tone cascade (the paper's reduction).
//!
//! ```
//! use pitsil_core::{hpr, DVec3, Inversion};
//! // A unit cube's corners seen from far away along +x: the four corners of the near face are visible.
//! let pts: Vec<DVec3> = (0..8)
//!     .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
//!     .collect();
//! let visible = hpr(&pts, DVec3::new(10.0, 0.5, 0.5), Inversion::Exponential { gamma: -0.5 }).unwrap();
//! assert_eq!(visible, vec![1, 3, 5, 7]);
//! ```
#![forbid(unsafe_code)]

pub mod cancel;
pub mod gamma;
pub mod hull;
pub mod inversion;
pub mod noise;
pub mod operators;
mod parallel;
pub mod predicates;
pub mod progressive;
pub mod reduce;
pub mod rng;
pub mod validate;

pub use glam::DVec3;
pub use hull::{hull_vertices, ConvexHull, HullError};
pub use inversion::Inversion;
pub use operators::{hpr, tpo, OperatorError};
pub use reduce::{reduce, GammaChoice, Level, ReduceError, ReduceOptions, Reduction};

/// Reinterprets a slice of `[f64; 3]` as a slice of [`DVec3`] without copying.
///
/// ```
/// let raw = vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
/// let pts = pitsil_core::as_dvec3(&raw);
/// assert_eq!(pts[1].y, 5.0);
/// ```
pub fn as_dvec3(points: &[[f64; 3]]) -> &[DVec3] {
    bytemuck::cast_slice(points)
}

/// Reinterprets a mutable slice of `[f64; 3]` as a mutable slice of [`DVec3`] without copying.
///
/// ```
/// let mut raw = vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
/// pitsil_core::as_dvec3_mut(&mut raw)[0].x = 7.0;
/// assert_eq!(raw[0], [7.0, 2.0, 3.0]);
/// ```
pub fn as_dvec3_mut(points: &mut [[f64; 3]]) -> &mut [DVec3] {
    bytemuck::cast_slice_mut(points)
}

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
