//! Library side of the pitsil CLI: argument parsing, file handling, commands and rendering.
//! `pitsil-core` does the computation; this crate owns everything that touches files.
pub mod app;
mod args;
mod commands;
mod drawing;
mod error;
mod input;
mod memory;
mod output;
mod progress;
pub mod render;
