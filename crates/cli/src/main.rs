//! The `pitsil` binary: everything lives in the library side (`pitsil::app`).
use std::process::ExitCode;

#[global_allocator]
static ALLOC: pitsil::huge_pages::HugePageAlloc = pitsil::huge_pages::HugePageAlloc;

fn main() -> ExitCode {
    pitsil::app::main()
}
