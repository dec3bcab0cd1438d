//! E57 (through the `e57` crate; panics inside it are caught by our front end).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    pitsil_fuzz::tolerate_caught_panics();
    pitsil_fuzz::read_and_check(data, Format::E57, &ReadOptions::default());
});
