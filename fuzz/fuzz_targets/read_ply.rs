//! PLY front end: in memory (`read_bytes`) and streamed from a file (`read`, binary PLY).
#![no_main]
use libfuzzer_sys::fuzz_target;
use pitsil_io::{Format, ReadOptions};

fuzz_target!(|data: &[u8]| {
    // Finding 5 (fixed; fuzz_regressions.rs, ply_header_number_overflow_in_memory and
    // ply_header_number_overflow_from_file): a header number beyond u64 made ply-rs 0.1.3 panic;
    // pitsil-io now rejects it before ply-rs sees it, so such inputs are checked like any other.
    let mem = pitsil_fuzz::read_and_check(data, Format::Ply, &ReadOptions::default());
    // The streaming reader (binary PLY from disk) must agree with the in-memory one.
    if data.is_empty() || data.starts_with(&[0x1f, 0x8b]) {
        return;
    }
    let path = pitsil_fuzz::scratch_file("ply", data);
    let disk = pitsil_io::read(&path, &ReadOptions::default());
    if let Ok(c) = &disk {
        pitsil_fuzz::check_cloud(c);
    }
    match (&mem, &disk) {
        (Some(a), Ok(b)) => {
            assert_eq!(
                a.positions.len(),
                b.positions.len(),
                "stream and memory readers differ"
            );
            for (p, q) in a.positions.iter().zip(&b.positions) {
                assert!(
                    p.iter()
                        .zip(q)
                        .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan())),
                    "stream and memory readers differ: {p:?} vs {q:?}"
                );
            }
            assert_eq!(a.grid, b.grid);
            assert_eq!(a.attribute_names(), b.attribute_names());
        }
        (None, Err(_)) => {}
        (a, b) => panic!(
            "stream and memory readers disagree: memory {} / stream {}",
            if a.is_some() { "ok" } else { "error" },
            match b {
                Ok(_) => "ok".to_string(),
                Err(e) => format!("error: {e}"),
            }
        ),
    }
});
