#!/usr/bin/env bash
# Runs every target in turn for SECONDS_PER_TARGET (default 300) seconds, one job at a time.
# Usage: bash fuzz/run_all.sh [seconds] [target...]; logs go to fuzz/logs/<target>.log.
# The corpus of each target is fuzz/corpus/<target> (gitignored), seeded from fuzz/seeds/<target>.
# MAX_LEN (default 4096) is libFuzzer's -max_len: longer corpus files are cut to it when loaded.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
secs=${1:-300}
max_len=${MAX_LEN:-4096}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    mapfile -t targets < <(cargo +nightly fuzz list)
fi
mkdir -p logs
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t"
    echo "== $t ($secs s, max_len $max_len)" >&2
    cargo +nightly fuzz run "$t" "corpus/$t" "seeds/$t" -- \
        -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -max_len="$max_len" \
        -print_final_stats=1 > "logs/$t.log" 2>&1
    echo "   exit $? ; $(grep -E 'stat::number_of_executed_units|stat::peak_rss_mb' "logs/$t.log" | tr '\n' ' ')" >&2
done
