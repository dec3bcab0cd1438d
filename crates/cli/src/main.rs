//! The `pitsil` command-line tool (being written).
fn main() {}
