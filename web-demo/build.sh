#!/usr/bin/env bash
# Builds the browser demo into web-demo/dist/ (a static site: open it from any static server).
# Installs what is missing: the wasm32 target, wasm-bindgen-cli at exactly the version in
# Cargo.lock, and the npm packages (npm ci). Re-running skips what is already there.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
DIST="$HERE/dist"
cd "$ROOT"

log() { echo "[build.sh] $*"; }

# 1. The wasm target.
if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  log "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

# 2. wasm-bindgen-cli: exactly the wasm-bindgen crate version resolved in Cargo.lock.
WB_VERSION="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)"
if [ -z "$WB_VERSION" ]; then
  echo "[build.sh] wasm-bindgen is not in Cargo.lock" >&2
  exit 1
fi
if ! command -v wasm-bindgen >/dev/null 2>&1 || [ "$(wasm-bindgen --version | awk '{print $2}')" != "$WB_VERSION" ]; then
  log "installing wasm-bindgen-cli $WB_VERSION"
  cargo install wasm-bindgen-cli --version "$WB_VERSION" --locked
fi

# 3. npm packages (three.js for the page; playwright-core and quickhull3d for tests and bench).
cd "$HERE"
if [ ! -f node_modules/.pitsil-lock ] || ! cmp -s package-lock.json node_modules/.pitsil-lock; then
  log "npm ci"
  npm ci --no-audit --no-fund
  cp package-lock.json node_modules/.pitsil-lock
fi
cd "$ROOT"

# 4. The wasm module and its JS bindings.
log "cargo build -p pitsil-wasm --target wasm32-unknown-unknown --profile wasm-release"
cargo build -p pitsil-wasm --target wasm32-unknown-unknown --profile wasm-release
WASM="$TARGET_DIR/wasm32-unknown-unknown/wasm-release/pitsil_wasm.wasm"
rm -rf "$DIST"
mkdir -p "$DIST/pkg" "$DIST/vendor/three/addons/controls"
wasm-bindgen --target web --no-typescript --out-dir "$DIST/pkg" "$WASM"

# 5. The page and vendored three.js (no CDN).
cp "$HERE"/src/*.html "$HERE"/src/*.js "$HERE"/src/*.css "$DIST/"
T="$HERE/node_modules/three"
cp "$T/build/three.module.js" "$T/build/three.core.js" "$T/LICENSE" "$DIST/vendor/three/"
cp "$T/examples/jsm/controls/OrbitControls.js" "$DIST/vendor/three/addons/controls/"

SIZE="$(wc -c < "$DIST/pkg/pitsil_wasm_bg.wasm")"
log "done: $DIST (pitsil_wasm_bg.wasm: $SIZE bytes)"
