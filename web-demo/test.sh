#!/usr/bin/env bash
# Tests of the browser demo: builds it (build.sh), runs the wasm crate's Rust tests, the Node
# tests of the wasm wrapper and readers, then drives headless Chromium against `pitsil reduce`.
# Prints "N passed, M failed" last; exits non-zero on any failure.
set -uo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
OUT="$HERE/test-output"
PASSED=0
FAILED=0
log() { echo "[test.sh] $*"; }
step_fail() { log "FAILED: $*"; FAILED=$((FAILED + 1)); }
finish() { echo "$PASSED passed, $FAILED failed"; [ "$FAILED" -eq 0 ]; exit $?; }

mkdir -p "$OUT"

# 1. Build (installs what is missing).
if ! bash "$HERE/build.sh"; then step_fail "build.sh"; finish; fi

# 2. Rust tests of pitsil-wasm (native; not in the workspace's default members).
log "cargo test -p pitsil-wasm"
if (cd "$ROOT" && cargo test -p pitsil-wasm 2>&1 | tee "$OUT/cargo-test.log" | tail -n 3); then
  n="$(grep -E '^test result:' "$OUT/cargo-test.log" | awk '{s += $4} END {print s + 0}')"
  f="$(grep -E '^test result:' "$OUT/cargo-test.log" | awk '{s += $6} END {print s + 0}')"
  PASSED=$((PASSED + n)); FAILED=$((FAILED + f))
  grep -q '^test result:' "$OUT/cargo-test.log" || step_fail "cargo test -p pitsil-wasm printed no result"
else
  step_fail "cargo test -p pitsil-wasm"
fi

# 3. Node tests of the wasm wrapper and the JS reader.
log "node --test test/wasm.test.mjs"
node --test "$HERE/test/wasm.test.mjs" > "$OUT/node-test.log" 2>&1
rc=$?
grep -E '^(not )?ok ' "$OUT/node-test.log"
n="$(awk '/^# pass / {print $3}' "$OUT/node-test.log")"
f="$(awk '/^# fail / {print $3}' "$OUT/node-test.log")"
PASSED=$((PASSED + ${n:-0})); FAILED=$((FAILED + ${f:-0}))
if [ "$rc" -ne 0 ] && [ "${f:-0}" -eq 0 ]; then cat "$OUT/node-test.log"; step_fail "node --test (exit $rc)"; fi

# 4. Chromium (Debian's; never a downloaded browser) and the CLI to compare with.
if [ ! -x /usr/bin/chromium ]; then
  log "installing Debian's chromium"
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  else
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  fi
fi
log "cargo build --release -p pitsil"
if ! (cd "$ROOT" && cargo build --release -p pitsil); then step_fail "cargo build --release -p pitsil"; finish; fi
PITSIL="$TARGET_DIR/release/pitsil"

# 5. Browser test against the CLI.
if ! node "$HERE/test/cases.mjs" "$PITSIL" "$ROOT/../shared/data" "$ROOT/data" "$OUT"; then
  step_fail "running pitsil reduce for the cases"; finish
fi
node "$HERE/test/browser.mjs" "$OUT/cases.json" | tee "$OUT/browser.log"
line="$(tail -n 1 "$OUT/browser.log")"
if [[ "$line" =~ ^([0-9]+)\ passed,\ ([0-9]+)\ failed$ ]]; then
  PASSED=$((PASSED + BASH_REMATCH[1])); FAILED=$((FAILED + BASH_REMATCH[2]))
else
  step_fail "browser test did not finish"
fi
finish
