#!/usr/bin/env bash
# A load-independent cost estimate of one in-process hull (the numbers BENCHMARKS.md quotes for
# the hull's design steps), from cachegrind: instructions, D1 misses and misses of a simulated
# 2 MB last level (about this machine's L2). It runs `hull_timing` with 0 and 1 iterations and
# prints the difference (the hull alone), and a rough time: I/4 + 12 cycles per D1 miss + 60 per
# L2 miss, at 2 GHz. Needs valgrind.
# Usage: bash benches/scripts/cost_model.sh [shell|sphere|cube]
# HULL_TIMING=path measures that build of `hull_timing` instead (say, one kept from another
# commit, to compare two builds under the same valgrind).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
w=${1:-shell}
if [ -n "${HULL_TIMING:-}" ]; then
    bin=$HULL_TIMING
else
    cargo build --release -q -p pitsil-benches --example hull_timing
    bin=target/release/examples/hull_timing
fi
run() {
    ITERS=$1 valgrind --tool=cachegrind --cache-sim=yes --LL=2097152,16,64 --cachegrind-out-file=/dev/null \
        "$bin" "$w" 2>&1 | grep -E "I *refs|D1  misses|LLd misses" | sed 's/,//g' | awk '{print $4}' | tr '\n' ' '
}
read -r i0 d0 l0 <<< "$(run 0)"
read -r i1 d1 l1 <<< "$(run 1)"
echo "$w: Minstr $(( (i1 - i0) / 1000000 ))  D1miss(k) $(( (d1 - d0) / 1000 ))  L2miss(k) $(( (l1 - l0) / 1000 ))  est_ms $(( ((i1 - i0) / 4 + (d1 - d0) * 12 + (l1 - l0) * 60) / 2000000 ))"
