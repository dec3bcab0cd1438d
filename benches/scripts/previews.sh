#!/usr/bin/env bash
# The kept fraction of the 1/F preview (`pitsil reduce --preview F`) against the full reduction's,
# from the default view (range files from their sensors), default options, on every file of
# ../shared/data and ../shared/data/extra. Prints a markdown table (the one in BENCHMARKS.md,
# "Previews of the shared files") and how many files are within 25%.
# Usage: bash benches/scripts/previews.sh [F]   (F = 16 by default)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
factor=${1:-16}
data=../shared/data
[ -d "$data" ] || { echo "previews.sh: $data is missing (the shared data, see its README)" >&2; exit 2; }
cargo build --release -q -p pitsil
bin=target/release/pitsil
echo "| file | finite points | range | full kept | 1/$factor preview kept | preview / full |"
echo "|---|---:|---|---:|---:|---:|"
within=0 total=0
for f in "$data"/*.* "$data"/extra/*; do
    case "$f" in *.md|*.txt) continue ;; esac
    [ -f "$f" ] || continue
    # Files the CLI refuses (too few finite points, unsupported variants) are left out.
    full=$("$bin" reduce "$f" --json 2>/dev/null) || continue
    preview=$("$bin" reduce "$f" --json --preview "$factor" 2>/dev/null) || continue
    row=$(python3 - "$f" "$full" "$preview" "$factor" <<'PY'
import json, math, os, sys
f, full, preview, factor = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3]), int(sys.argv[4])
finite, records = full["finite"], full["points"]
if finite == 0 or full["selected"] == 0:
    sys.exit(1)
# The subsample is drawn from the records; its finite part in proportion.
m = math.ceil(records / factor) * finite / records
kf, kp = full["selected"] / finite, preview["selected"] / m
mode = "sensor" if full["parameters"]["range"] else ""
print(f"| `{os.path.basename(f)}` | {finite:,} | {mode} | {100 * kf:.1f}% | {100 * kp:.1f}% | {kp / kf:.2f} |")
PY
) || continue
    echo "$row"
    total=$((total + 1))
    ratio=${row##*| }
    ratio=${ratio% |}
    if python3 -c "import sys; sys.exit(0 if abs(float('$ratio') - 1) <= 0.25 else 1)"; then
        within=$((within + 1))
    fi
done
echo
echo "Within 25%: $within of $total files."
