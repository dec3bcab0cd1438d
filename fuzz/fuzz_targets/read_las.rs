//! LAS and LAZ (through the `las` crate; panics inside it are caught by our front end).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    pitsil_fuzz::tolerate_caught_panics();
    // `Format::Las` and `Format::Laz` take the same path: the `las` crate sees compression in
    // the header; the format only labels the cloud.
    pitsil_fuzz::read_and_check(data, Format::Las, &ReadOptions::default());
});
