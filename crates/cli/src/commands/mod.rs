//! The subcommands, one module each; `plan` is what the reducing commands share, `outputs` and
//! `errors` what all of them share.

mod errors;
mod info;
mod operators;
mod outputs;
mod panels;
mod plan;
mod reduce;
mod turntable;

pub use info::info;
pub use operators::{hull, occluding, visible};
pub use panels::render;
pub use reduce::reduce;
pub use turntable::turntable;
