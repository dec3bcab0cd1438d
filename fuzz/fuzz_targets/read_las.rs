//! LAS and LAZ (through the `las` crate; panics inside it are caught by our front end).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    pitsil_fuzz::tolerate_caught_panics();
    // Known bug (fuzz_regressions.rs, laz_absurd_chunk_count_*): the laz crate allocates
    // 16 bytes per claimed chunk up front. Skipped unless PITSIL_FUZZ_KNOWN_BUGS is set.
    // Same for an EVLR length (laz_absurd_evlr_length_is_an_error).
    if !pitsil_fuzz::known_bugs_enabled()
        && (pitsil_fuzz::laz_chunk_count_absurd(data) || pitsil_fuzz::las_evlr_length_absurd(data))
    {
        return;
    }
    // `Format::Las` and `Format::Laz` take the same path: the `las` crate sees compression in
    // the header; the format only labels the cloud.
    pitsil_fuzz::read_and_check(data, Format::Las, &ReadOptions::default());
});
