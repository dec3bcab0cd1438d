//! Memory planning for a reduction: refuse a cloud that cannot fit before any hull starts, and
//! run the levels one at a time when running them in parallel would not fit.

use crate::args::InputArgs;
use crate::error::CliError;
use crate::progress::note;
use pitsil_core::ReduceOptions;

/// Bytes per point one cascade needs with one hull at a time (measured ~185 on the 437k dragon,
/// with margin), and per extra hull running in parallel.
const BYTES_PER_POINT_SEQUENTIAL: u64 = 240;
const BYTES_PER_POINT_PER_EXTRA_HULL: u64 = 200;

/// `MemAvailable` from /proc/meminfo, in bytes (None where unknown).
fn available_memory() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = s.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Refuses a cloud that cannot fit before any hull starts, and runs the levels one at a time
/// when running them in parallel would not fit (the result is the same either way).
pub fn memory_plan(
    input: &InputArgs,
    n: usize,
    mut options: ReduceOptions,
) -> Result<ReduceOptions, CliError> {
    let Some(avail) = available_memory() else {
        return Ok(options);
    };
    let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
    let need = n as u64 * BYTES_PER_POINT_SEQUENTIAL;
    if need > avail {
        return Err(CliError::Bad(format!(
            "{}: {n} points need about {:.1} GiB for the reduction but only {:.1} GiB of memory is available",
            input.input.display(),
            gib(need),
            gib(avail)
        )));
    }
    let threads = std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
        .filter(|&t| t > 0)
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|t| t.get() as u64)
                .unwrap_or(1)
        });
    let parallel_need = need + n as u64 * BYTES_PER_POINT_PER_EXTRA_HULL * threads.saturating_sub(1);
    if options.parallel && threads > 1 && parallel_need > avail / 10 * 8 {
        note(
            input,
            &format!(
                "running the levels one at a time: in parallel they would need {:.1} GiB of the {:.1} GiB available",
                gib(parallel_need),
                gib(avail)
            ),
        );
        options.parallel = false;
    }
    Ok(options)
}
