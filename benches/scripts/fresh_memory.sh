#!/bin/bash
# What fresh memory costs `pitsil reduce`: the paper's cascade on the full dragon (as a binary
# PLY, like compare_reduce.py), with mimalloc's huge pages and without (MIMALLOC_ALLOW_THP=0),
# run back to back (after an untimed run of the same setting) and after IDLE seconds of idle
# (this VM hands memory left free for several seconds back to its host, and touching it again
# costs more). The settings alternate.
#
# Usage: benches/scripts/fresh_memory.sh [ROUNDS=6] [IDLE=9] [PITSIL=target/release/pitsil]
# Prints the median wall, user and system seconds of each case.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
rounds=${1:-6}
idle=${2:-9}
pitsil=${3:-$here/../../target/release/pitsil}
model=$here/../../../shared/data/extra/stanford_dragon_vrip.ply.gz
[ -f "$model" ] || { echo "fresh_memory.sh: $model is missing (../shared/data)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python=$(bash "$here/venv.sh")
"$python" -c "
import sys; sys.path.insert(0, '$here')
import compare_reduce as cr, numpy as np
pts = cr.read_ascii_ply('$model'); cr.write_ply('$tmp/dragon.ply', pts)
lo, hi = pts.min(0), pts.max(0)
c = (lo + hi) / 2 + np.array([0.0, 0.0, 1.5 * np.linalg.norm(hi - lo)])
print(','.join(repr(float(x)) for x in c))" > "$tmp/viewpoint"
run() {
  /usr/bin/time -f "$1 %e %U %S" env $2 "$pitsil" reduce "$tmp/dragon.ply" --viewpoint "$(cat "$tmp/viewpoint")" \
    --gamma-v -1e-5 --pit-e 0.01,0.002,0.001 --tones 1,0.5,0.25 --sil-e 0.01,0.002,0.001 \
    --sil-tones 1,0.5,0.25 --seed 1 --indices "$tmp/sel.txt" -q 2>&1 | tail -1
}
for _ in $(seq "$rounds"); do
  for thp in 1 0; do
    # Back to back: right after an untimed run of the same setting (a run after one without
    # huge pages finds the memory just freed in 4 KiB pieces, not as free huge pages).
    run warm-up "MIMALLOC_ALLOW_THP=$thp" > /dev/null
    run "back-to-back,huge-pages=$thp" "MIMALLOC_ALLOW_THP=$thp"
  done
  for thp in 1 0; do
    sleep "$idle"
    run "after-${idle}s-idle,huge-pages=$thp" "MIMALLOC_ALLOW_THP=$thp"
  done
done | "$python" -c "
import sys, statistics as st
d = {}
for line in sys.stdin:
    k, e, u, s = line.split()
    d.setdefault(k, []).append((float(e), float(u), float(s)))
for k, v in d.items():
    print('%-32s wall %.3f s  user %.3f s  system %.3f s  (median of %d)' % (
        k, st.median(x[0] for x in v), st.median(x[1] for x in v), st.median(x[2] for x in v), len(v)))
"
