//! LAS and LAZ (through the `las` crate; panics inside it are caught by our front end).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    pitsil_fuzz::tolerate_caught_panics();
    let fmt = if data.first().is_some_and(|b| b & 1 == 1) { Format::Laz } else { Format::Las };
    pitsil_fuzz::read_and_check(data, fmt, &ReadOptions::default());
});
