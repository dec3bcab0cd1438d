//! WebAssembly bindings of `pitsil-core` (being written).
