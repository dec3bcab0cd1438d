//! Library side of the pitsil CLI: argument parsing, file handling, commands and rendering.
//! `pitsil-core` does the computation; this crate owns everything that touches files.
pub mod app;
mod args;
mod commands;
mod input;
mod output;
pub mod render;
