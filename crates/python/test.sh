#!/usr/bin/env bash
# Builds and tests the Python package: a virtual environment in the cargo target folder (reused
# when present), `pip install ./crates/python[test]` from the project's own files, the CLI binary
# the parity tests compare against, then pytest. Works on a fresh machine (installs Debian's
# libusb-1.0-0 for Open3D when missing) and from a clean clone.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
venv="$target/python-venv"
python="${PYTHON:-python3}"

if ! ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0'; then
  echo "test.sh: installing libusb-1.0-0 (needed by open3d)"
  if [ "$(id -u)" = 0 ]; then sudo=""; else sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq libusb-1.0-0
fi

if [ ! -x "$venv/bin/python" ]; then
  echo "test.sh: creating $venv"
  "$python" -m venv "$venv"
  "$venv/bin/python" -m pip install -q --upgrade pip
fi
echo "test.sh: pip install ./crates/python[test]"
"$venv/bin/python" -m pip install -q "./crates/python[test]"

echo "test.sh: cargo build --release -p pitsil (the CLI the parity tests compare against)"
cargo build --release -q -p pitsil
export PITSIL_CLI="$target/release/pitsil"

echo "test.sh: pytest"
cd "$root/crates/python"
"$venv/bin/python" -m pytest -q tests "$@"
