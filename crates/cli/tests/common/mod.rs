//! Helpers shared by the CLI's integration tests: the golden-image comparison.
//! (PNG decoding is `pitsil::render::decode_png`, the library's one decoder.)

#![allow(dead_code)]

use std::path::Path;

use pitsil::render::{decode_png, write_png, Image};

/// How close an image must be to its golden.
#[derive(Clone, Copy, Debug)]
pub enum Tolerance {
    /// Every byte equal: for pipelines that are a deterministic function of their inputs.
    Exact,
    /// Fewer than `per_mille` / 1000 of the pixels differ by more than `max_diff` in a channel.
    Pixels {
        /// Largest channel difference that does not count.
        max_diff: u8,
        /// Allowed fraction of counted pixels, in thousandths.
        per_mille: usize,
    },
}

/// Compares `img` with the golden PNG at `golden`, or rewrites the golden when
/// `PITSIL_BLESS=1`. On a mismatch this run's image is written to `CARGO_TARGET_TMPDIR` for a look.
pub fn check_golden(golden: &Path, img: &Image, tolerance: Tolerance) {
    if std::env::var("PITSIL_BLESS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        write_png(golden, img).unwrap();
        eprintln!("blessed {}", golden.display());
        return;
    }
    let bytes = std::fs::read(golden).unwrap_or_else(|e| {
        panic!(
            "cannot read the golden {}: {e}; run with PITSIL_BLESS=1 to create it",
            golden.display()
        )
    });
    let want = decode_png(&bytes).unwrap();
    assert_eq!(
        (img.width, img.height),
        (want.width, want.height),
        "size differs from {}",
        golden.display()
    );
    let (max_diff, per_mille) = match tolerance {
        Tolerance::Exact => (0, 0),
        Tolerance::Pixels { max_diff, per_mille } => (max_diff, per_mille),
    };
    let mut differing = 0usize;
    let mut worst = 0u8;
    for (a, b) in img.rgb.chunks(3).zip(want.rgb.chunks(3)) {
        let d = a.iter().zip(b).map(|(&x, &y)| x.abs_diff(y)).max().unwrap();
        worst = worst.max(d);
        if d > max_diff {
            differing += 1;
        }
    }
    let pixels = img.width as usize * img.height as usize;
    let fails = match tolerance {
        Tolerance::Exact => differing > 0,
        Tolerance::Pixels { .. } => differing * 1000 >= pixels * per_mille,
    };
    if fails {
        let actual = Path::new(env!("CARGO_TARGET_TMPDIR")).join(golden.file_name().unwrap());
        write_png(&actual, img).unwrap();
        panic!(
            "{differing} of {pixels} pixels differ by more than {max_diff} (worst {worst}) from {}; \
             this run's image is {}; if the change is intended, rerun with PITSIL_BLESS=1",
            golden.display(),
            actual.display()
        );
    }
}
