//! LAS and LAZ (through the `las` crate; panics inside it are caught by our front end).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    pitsil_fuzz::tolerate_caught_panics();
    // Findings 6 and 7 (fixed; fuzz_regressions.rs, laz_absurd_chunk_count_is_an_error and
    // las_absurd_evlr_length_is_an_error): a LAZ chunk count or a LAS 1.4 EVLR length larger
    // than the file made the laz/las crates allocate absurd amounts up front; pitsil-io's
    // `precheck_las` now rejects both, so such inputs are checked like any other.
    // `Format::Las` and `Format::Laz` take the same path: the `las` crate sees compression in
    // the header; the format only labels the cloud.
    pitsil_fuzz::read_and_check(data, Format::Las, &ReadOptions::default());
});
