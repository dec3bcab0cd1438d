//! WebAssembly bindings of `pitsil-core`: the npm package `pitsil` and the browser demo (`web-demo/`).
//!
//! A thin wasm-bindgen layer: it converts typed arrays to and from the core's types and turns the
//! core's errors into JS exceptions carrying the core's message. It has no logic of its own.
//!
//! * [`Options`]: the reduction's options (γv, pit and silhouette levels, seed, range mode).
//! * [`Cloud`]: the points (from a `Float64Array` or `Float32Array`, xyz interleaved) with reusable
//!   hull buffers; runs the whole reduction, HPR, or the per-level pieces.
//! * [`job_count`], [`job_name`], [`Cloud::prepare_view`], [`Cloud::visible_set`],
//!   [`Cloud::job_set`] and [`Cloud::combine`]: the pieces that let the cascade's hulls run in
//!   separate Web Workers (the rays of a view computed once per worker, [`view`]). `combine` of
//!   the jobs' sets gives exactly what [`Cloud::reduce`] gives.
//! * [`Cloud::visible`] (HPR, as `pitsil visible`) and [`Cloud::hull_vertices`] (the exact
//!   convex hull's vertices).
//! * [`read_cloud`]: the CLI's readers (`pitsil-io` without LAS/E57), so that a page sees
//!   exactly the coordinates that `pitsil reduce` sees, and the CLI's dropping of non-finite
//!   records ([`LoadedCloud::finite_positions`], [`LoadedCloud::file_indices`]).
//!
//! The npm package `pitsil` (`crates/wasm/js/`, built by `crates/wasm/build-npm.sh`) wraps these
//! bindings in plain functions and a worker pool.
//!
//! All point indices are 0-based positions in the array given to the [`Cloud`]. The core needs
//! finite coordinates: the demo drops non-finite points first and maps indices back to the file.
//!
//! Label arrays of a [`Reduction`] hold one byte per point; the packed [`Reduction::labels`]
//! encoding is bit 0 = visible (in `V`), bit 1 = in some pit level, bit 2 = in some silhouette
//! level, bit 3 = selected.

mod cloud;
mod jobs;
mod options;
mod read;
mod reduction;
pub mod view;

pub use cloud::Cloud;
pub use jobs::{job_count, job_name};
pub use options::Options;
pub use read::{read_cloud, try_read_cloud, LoadedCloud};
pub use reduction::{Reduction, LABEL_PIT, LABEL_SELECTED, LABEL_SIL, LABEL_VISIBLE};
use wasm_bindgen::prelude::*;

/// The preview subsample of a cloud of `n` points (`pitsil_core::progressive::preview_indices`):
/// `⌈n / factor⌉` ascending indices, the same for every viewpoint (`seed` is a `BigInt` in JS).
#[wasm_bindgen(js_name = previewIndices)]
pub fn preview_indices(n: u32, factor: u32, seed: u64) -> Vec<u32> {
    pitsil_core::progressive::preview_indices(n as usize, factor as usize, seed)
}

#[cfg(test)]
mod tests;
