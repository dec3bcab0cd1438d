#!/usr/bin/env bash
# Builds the browser demo into web-demo/dist/ (a static site: open it from any static server).
# The demo uses the npm package `pitsil` as an outside app does: crates/wasm/build-npm.sh builds
# and packs it (installing the wasm32 target and wasm-bindgen-cli when missing), and its tarball is
# unpacked into dist/vendor/pitsil/, which the page's import map names `pitsil` and `pitsil/pool`.
# Also installs the npm packages of the page and its tests (npm ci). Re-running skips what is
# already there.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
DIST="$HERE/dist"

log() { echo "[build.sh] $*"; }

# 1. npm packages (three.js for the page; playwright-core and quickhull3d for tests and bench).
cd "$HERE"
if [ ! -f node_modules/.pitsil-lock ] || ! cmp -s package-lock.json node_modules/.pitsil-lock; then
  log "npm ci"
  npm ci --no-audit --no-fund
  cp package-lock.json node_modules/.pitsil-lock
fi

# 2. The npm package pitsil, packed.
log "crates/wasm/build-npm.sh --pack"
TGZ="$(bash "$ROOT/crates/wasm/build-npm.sh" --pack)"

# 3. The page, the package as published, and vendored three.js (no CDN).
rm -rf "$DIST"
mkdir -p "$DIST/vendor/pitsil" "$DIST/vendor/three/addons/controls"
tar -xzf "$TGZ" -C "$DIST/vendor/pitsil" --strip-components=1
cp "$HERE"/src/*.html "$HERE"/src/*.js "$HERE"/src/*.css "$DIST/"
T="$HERE/node_modules/three"
cp "$T/build/three.module.js" "$T/build/three.core.js" "$T/LICENSE" "$DIST/vendor/three/"
cp "$T/examples/jsm/controls/OrbitControls.js" "$DIST/vendor/three/addons/controls/"

SIZE="$(wc -c < "$DIST/vendor/pitsil/pitsil_bg.wasm")"
log "done: $DIST (pitsil $(basename "$TGZ" .tgz | sed 's/^pitsil-//'), pitsil_bg.wasm: $SIZE bytes)"
