//! The `pitsil` binary: everything lives in the library side (`pitsil::app`).
use std::process::ExitCode;

/// mimalloc instead of the system allocator: a reduction touches about 280 bytes per point in a
/// few large buffers (faces, images, orders), and glibc maps each of them afresh in 4 KiB pages,
/// so the kernel's page faults took about a tenth of the CPU time of `pitsil reduce` on the
/// 437k-point dragon (32,000 faults); mimalloc's segments need about 600.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    pitsil::app::main()
}
