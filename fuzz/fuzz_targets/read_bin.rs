//! Raw float32 records; the first byte picks the column count (0 = default 4, else 1..=16).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    let Some((&k, rest)) = data.split_first() else {
        return;
    };
    let cols = k % 17;
    let opts = ReadOptions {
        bin_columns: if cols == 0 { None } else { Some(cols as usize) },
        ..Default::default()
    };
    if let Some(c) = pitsil_fuzz::read_and_check(rest, Format::Bin, &opts) {
        let rec = 4 * opts.bin_columns.unwrap_or(4);
        if !rest.starts_with(&[0x1f, 0x8b]) {
            assert_eq!(c.positions.len() * rec, rest.len());
        }
    }
});
