#!/usr/bin/env bash
# Builds every fuzz target (CI: `bash fuzz/build.sh`). Installs cargo-fuzz when it is missing.
# Needs the nightly toolchain (`rustup toolchain install nightly`). See FUZZING.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "installing cargo-fuzz" >&2
    cargo install cargo-fuzz --locked
fi

# The fuzz crate is its own workspace: its build directory is fuzz/target unless
# CARGO_TARGET_DIR says otherwise.
cargo +nightly fuzz build "$@"
echo "built: $(cargo +nightly fuzz list | tr '\n' ' ')" >&2
