#!/usr/bin/env bash
# Builds the npm package `pitsil` into crates/wasm/npm/ (generated: rebuilt from scratch each
# time): the wasm module of this crate and its wasm-bindgen glue (pitsil.js, pitsil_bg.wasm,
# pitsil.d.ts), the hand-written modules, types and README of js/, the licence files of the
# repository root, and js/package.json with the crate's version. `npm pack` in npm/ (or
# `bash build-npm.sh --pack`) then gives pitsil-VERSION.tgz.
# Installs what is missing: the wasm32 target and wasm-bindgen-cli at exactly the version in
# Cargo.lock. Prints the package directory (and the tarball with --pack) last.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
OUT="$HERE/npm"
PACK=0
for a in "$@"; do
  case "$a" in
    --pack) PACK=1 ;;
    *) echo "[build-npm.sh] unknown argument '$a' (the only option is --pack)" >&2; exit 2 ;;
  esac
done
log() { echo "[build-npm.sh] $*" >&2; }
die() { echo "[build-npm.sh] error: $*" >&2; exit 1; }
cd "$ROOT"

# The licence files go into the package; without them there is nothing to publish.
for f in LICENSE-MIT LICENSE-APACHE; do
  [ -f "$ROOT/$f" ] || die "$ROOT/$f is missing: the package must carry the licence (MIT OR Apache-2.0)"
done
command -v node >/dev/null 2>&1 || die "node is not installed (Node >= 20 is needed to write package.json)"

# 1. The wasm target.
if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  log "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

# 2. wasm-bindgen-cli: exactly the wasm-bindgen crate version resolved in Cargo.lock.
WB_VERSION="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)"
[ -n "$WB_VERSION" ] || die "wasm-bindgen is not in Cargo.lock"
if ! command -v wasm-bindgen >/dev/null 2>&1 || [ "$(wasm-bindgen --version | awk '{print $2}')" != "$WB_VERSION" ]; then
  log "installing wasm-bindgen-cli $WB_VERSION"
  cargo install wasm-bindgen-cli --version "$WB_VERSION" --locked
fi

# 3. The wasm module and its glue (ES module for browsers, bundlers and Node).
log "cargo build -p pitsil-wasm --target wasm32-unknown-unknown --profile wasm-release"
cargo build -p pitsil-wasm --target wasm32-unknown-unknown --profile wasm-release >&2
WASM="$TARGET_DIR/wasm32-unknown-unknown/wasm-release/pitsil_wasm.wasm"
rm -rf "$OUT"
mkdir -p "$OUT"
wasm-bindgen --target web --out-name pitsil --out-dir "$OUT" "$WASM"

# 4. The hand-written sources and the licences.
cp "$HERE"/js/*.js "$HERE"/js/*.d.ts "$HERE"/js/README.md "$OUT/"
cp "$ROOT/LICENSE-MIT" "$ROOT/LICENSE-APACHE" "$OUT/"

# 5. package.json: the template with the crate's version (and repository, when it is a real one).
META="$(cargo metadata --no-deps --format-version 1)"
PITSIL_META="$META" node --input-type=module -e '
import fs from "node:fs";
const [template, out] = process.argv.slice(1);
const crate = JSON.parse(process.env.PITSIL_META).packages.find((p) => p.name === "pitsil-wasm");
const pkg = JSON.parse(fs.readFileSync(template, "utf8"));
pkg.version = crate.version;
if (crate.repository && !/example\.invalid/.test(crate.repository)) {
  pkg.repository = { type: "git", url: `git+${crate.repository.replace(/\/$/, "")}.git`, directory: "crates/wasm" };
}
for (const f of pkg.files) {
  if (!fs.existsSync(new URL(f, `file://${out}/`))) throw new Error(`build-npm.sh: ${f} of package.json "files" was not built`);
}
fs.writeFileSync(`${out}/package.json`, JSON.stringify(pkg, null, 2) + "\n");
' "$HERE/js/package.json" "$OUT"

SIZE="$(wc -c < "$OUT/pitsil_bg.wasm")"
log "package built in $OUT (pitsil_bg.wasm: $SIZE bytes)"
if [ "$PACK" -eq 1 ]; then
  TGZ="$(cd "$OUT" && npm pack --silent 2>/dev/null | tail -n 1)"
  [ -f "$OUT/$TGZ" ] || die "npm pack wrote no tarball"
  log "packed $OUT/$TGZ"
  echo "$OUT/$TGZ"
else
  echo "$OUT"
fi
