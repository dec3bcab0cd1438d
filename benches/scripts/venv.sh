#!/usr/bin/env bash
# The Python benchmarks' competitors and tools: a virtual environment in the cargo target folder
# (reused when present) with numpy and scipy (qhull) from PyPI. Prints the environment's python,
# so that `"$(bash benches/scripts/venv.sh)" benches/scripts/compare_reduce.py` works on a fresh
# machine; `. target/bench-venv/bin/activate` makes it the `python3` of a shell.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
venv="${CARGO_TARGET_DIR:-$root/target}/bench-venv"
if [ ! -x "$venv/bin/python" ]; then
  echo "venv.sh: creating $venv" >&2
  "${PYTHON:-python3}" -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import numpy, scipy" 2>/dev/null; then
  echo "venv.sh: pip install numpy scipy" >&2
  "$venv/bin/python" -m pip install -q numpy scipy >&2
fi
echo "$venv/bin/python"
