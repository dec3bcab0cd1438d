#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    pitsil_fuzz::read_and_check(data, Format::Pcd, &ReadOptions::default());
});
