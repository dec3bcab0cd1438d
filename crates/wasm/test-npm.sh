#!/usr/bin/env bash
# Tests of the npm package `pitsil` as a user gets it: builds and packs it (build-npm.sh
# --pack), installs the tarball into an empty temporary project (offline, from the tarball; esbuild,
# Vite, typescript and playwright-core come from the registry), then checks against the CLI
# (`pitsil reduce / visible / hull --indices` on data/bunny.ply, npm-test/expected.mjs):
#   - the tarball's contents and package.json;
#   - Node: the API, its results and its errors, and the @example blocks of index.d.ts
#     (npm-test/node-test.mjs);
#   - TypeScript: `tsc --noEmit` of npm-test/types.ts against the package's .d.ts;
#   - headless Chromium (Debian's, through playwright-core): the same checks plus the worker
#     pool and its cancellation, bundled by esbuild, bundled by Vite and through an import map
#     (browser-test.mjs).
# Prints "N passed, M failed" last; exits non-zero on any failure. KEEP_TMP=1 keeps the project.
set -uo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
PASSED=0
FAILED=0
log() { echo "[test-npm.sh] $*"; }
fail() { log "FAILED: $*"; FAILED=$((FAILED + 1)); }
pass() { log "ok $*"; PASSED=$((PASSED + 1)); }
finish() { echo "$PASSED passed, $FAILED failed"; [ "$FAILED" -eq 0 ]; exit $?; }
# Adds the "N passed, M failed" last line of a step's output to the totals.
count() {
  local line
  line="$(tail -n 1 "$1")"
  if [[ "$line" =~ ^([0-9]+)\ passed,\ ([0-9]+)\ failed$ ]]; then
    PASSED=$((PASSED + BASH_REMATCH[1])); FAILED=$((FAILED + BASH_REMATCH[2]))
  else
    fail "$2 did not finish"
  fi
}

# 1. The package, packed.
TGZ="$(bash "$HERE/build-npm.sh" --pack)" || { fail "build-npm.sh --pack"; finish; }
log "tarball: $TGZ"

# 2. The tarball holds what a user needs, and package.json says how to load it.
LIST="$(tar -tzf "$TGZ")"
missing=""
for f in package.json README.md LICENSE-MIT LICENSE-APACHE index.js node.js index.d.ts pool.js pool.d.ts worker.js internal.js pitsil.js pitsil.d.ts pitsil_bg.wasm; do
  grep -qx "package/$f" <<<"$LIST" || missing="$missing $f"
done
if [ -z "$missing" ]; then pass "the tarball holds the wasm, the modules, the .d.ts, README and licences"; else fail "the tarball lacks:$missing"; fi
if tar -xzOf "$TGZ" package/package.json | node -e '
  const p = JSON.parse(require("fs").readFileSync(0, "utf8"));
  const want = JSON.stringify({ types: "./index.d.ts", node: "./node.js", default: "./index.js" });
  const ok = p.name === "pitsil" && !p.private && /^\d+\.\d+\.\d+/.test(p.version) && p.type === "module" &&
    JSON.stringify(p.exports["."]) === want && p.exports["./pool"].default === "./pool.js" && p.license === "MIT OR Apache-2.0";
  if (!ok) { console.error(JSON.stringify(p, null, 2)); process.exit(1); }'; then
  pass "package.json: pitsil, not private, exports . and ./pool"
else
  fail "package.json of the tarball"
fi
grep -q "from 'three'" <(tar -xzOf "$TGZ" package/README.md) && pass "README has the three.js example" || fail "README lacks the three.js example"

# 3. The CLI's results to compare with.
log "cargo build --release -p pitsil"
if ! (cd "$ROOT" && cargo build --release -p pitsil); then fail "cargo build --release -p pitsil"; finish; fi
PROJECT="$(mktemp -d "${TMPDIR:-/tmp}/pitsil-npm-test.XXXXXX")"
if [ "${KEEP_TMP:-0}" = 1 ]; then log "project kept: $PROJECT"; else trap 'rm -rf "$PROJECT"' EXIT; fi
cp -r "$HERE"/npm-test/* "$PROJECT/"
cp "$ROOT/data/bunny.ply" "$PROJECT/"
if ! node "$HERE/npm-test/expected.mjs" "$TARGET_DIR/release/pitsil" "$ROOT/data/bunny.ply" "$PROJECT/expected.json"; then
  fail "running the CLI for expected.json"; finish
fi

# 4. An empty project: the test tools from the registry (npm-test/package-lock.json), then the
#    tarball, offline.
cd "$PROJECT"
log "npm ci (esbuild, Vite, typescript, playwright-core) in $PROJECT"
if ! npm ci --no-audit --no-fund --loglevel=error >npm-install.log 2>&1; then cat npm-install.log; fail "npm ci of the test tools"; finish; fi
if npm install --offline --no-audit --no-fund --loglevel=error "$TGZ" >npm-install-pitsil.log 2>&1 && [ -f node_modules/pitsil/pitsil_bg.wasm ]; then
  pass "npm install --offline of the tarball"
else
  cat npm-install-pitsil.log; fail "npm install --offline $TGZ"; finish
fi

# 5. Node.
log "node node-test.mjs"
node node-test.mjs | tee node-test.log
count node-test.log "the Node test"

# 6. TypeScript.
log "tsc --noEmit (types.ts)"
if npx --no-install tsc -p tsconfig.json; then pass "tsc --noEmit of types.ts against the .d.ts"; else fail "tsc --noEmit of types.ts"; fi

# 7. Chromium: bundled by esbuild, bundled by Vite, and without a bundler.
if [ ! -x /usr/bin/chromium ]; then
  log "installing Debian's chromium"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq && $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
log "esbuild app.js and the pool's worker into dist/"
if npx --no-install esbuild app.js worker=node_modules/pitsil/worker.js --bundle --format=esm --platform=browser \
    --outdir=dist --log-level=warning; then
  cp bundled.html dist/ && cp node_modules/pitsil/pitsil_bg.wasm dist/
  pass "esbuild bundles the package"
else
  fail "esbuild"
fi
log "vite build (vite/ into vite-dist/)"
cp app.js checks.js vite/
if (cd vite && npx --no-install vite build --logLevel warn); then pass "Vite bundles the package"; else fail "vite build"; fi
log "node browser-test.mjs"
node browser-test.mjs | tee browser-test.log
count browser-test.log "the Chromium test"
finish
