#!/usr/bin/env bash
# Browser tests of the explorer (issue 7), from a fresh machine:
#   1. installs what they need: the wasm32 target, Debian's chromium, playwright-core (npm ci);
#   2. checks the committed web/pkg (wasm-bindgen's output, committed so that the CLI compiles
#      without the wasm toolchain) against the source: it builds the wasm with cargo (the build
#      is reproducible across checkout paths, see build-web.sh) and compares its SHA-256 with
#      web/pkg/source.sha256. A mismatch fails at once with the command that fixes it (rebuild
#      and commit web/pkg); where the wasm-bindgen CLI of the crate's version is at hand, the
#      glue and base64 files are rebuilt too and must match byte for byte;
#   3. runs the wasm crate's host tests;
#   4. builds the CLI, starts `pitted serve --port 0` (a free port on 127.0.0.1), runs the browser
#      test (node --test, headless Chromium driven by playwright-core), stops the server.
# Closing line: `web: N passed, N failed`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
start=$SECONDS
step() { echo "web.sh [$((SECONDS - start)) s] $*"; }
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
work=$(mktemp -d)
server_pid=
cleanup() {
  if [ -n "$server_pid" ]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# ---- 1. tools ----
step "wasm32 target"
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi
if [ ! -x /usr/bin/chromium ]; then
  step "installing chromium"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium chromium-driver > "$work/apt.log" 2>&1 || { cat "$work/apt.log"; exit 1; }
fi
step "$(/usr/bin/chromium --version 2>/dev/null | head -1)"
step "npm ci (playwright-core)"
(cd web/tests && npm ci --no-audit --no-fund --loglevel=error)

# ---- 2. web/pkg against the source ----
step "building the wasm (cargo)"
source_hash=$(crates/pitted-wasm/build-web.sh --source-hash 2> "$work/hash.log") || { cat "$work/hash.log"; exit 1; }
committed_hash=$(cat web/pkg/source.sha256 2>/dev/null || echo none)
stale="web.sh: the committed web/pkg is not built from this source: run crates/pitted-wasm/build-web.sh and commit web/pkg"
if [ "$source_hash" != "$committed_hash" ]; then
  echo "$stale (wasm sha256 $source_hash, web/pkg/source.sha256 $committed_hash)" >&2
  exit 1
fi
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' crates/pitted-wasm/Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" = "$want" ]; then
  step "rebuilding web/pkg with wasm-bindgen $want to compare"
  crates/pitted-wasm/build-web.sh "$work/pkg" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
  for f in pitted_wasm.js pitted_wasm_bg.wasm pitted_wasm_bg.wasm.js source.sha256; do
    cmp -s "$work/pkg/$f" "web/pkg/$f" || { echo "$stale (web/pkg/$f differs from a fresh build)" >&2; exit 1; }
  done
  step "web/pkg is up to date (wasm sha256 $source_hash, all files)"
else
  step "web/pkg is built from this source (wasm sha256 $source_hash); wasm-bindgen $want not installed, glue not rebuilt"
fi
step "wasm $(stat -c %s web/pkg/pitted_wasm_bg.wasm) bytes, glue $(stat -c %s web/pkg/pitted_wasm.js) bytes"

# ---- 3. host tests of the wasm crate ----
step "pitted-wasm: cargo fmt --check, host tests"
cargo fmt --manifest-path crates/pitted-wasm/Cargo.toml -- --check
if ! CARGO_TARGET_DIR="$root/crates/pitted-wasm/target" \
  cargo test --locked --manifest-path crates/pitted-wasm/Cargo.toml > "$work/wasm-test.log" 2>&1; then
  cat "$work/wasm-test.log"; echo "web.sh: pitted-wasm host tests failed" >&2; exit 1
fi
grep -E "^test |test result" "$work/wasm-test.log"

# ---- 4. CLI, server, browser test ----
step "building the CLI"
cargo build -p pitted-cli > "$work/cli.log" 2>&1 || { cat "$work/cli.log"; exit 1; }
tail -1 "$work/cli.log"
bin="${CARGO_TARGET_DIR:-$root/target}/debug/pitted"
step "starting pitted serve"
"$bin" serve --port 0 > "$work/serve.log" 2>&1 &
server_pid=$!
url=
for _ in $(seq 1 100); do
  url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$work/serve.log" | head -1 || true)
  [ -n "$url" ] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$work/serve.log"; echo "web.sh: pitted serve exited" >&2; exit 1; }
  sleep 0.2
done
[ -n "$url" ] || { echo "web.sh: pitted serve printed no address" >&2; exit 1; }
step "serving $url"
out="$root/web/tests/output"
rm -rf "$out"
mkdir -p "$out"
status=0
(cd web/tests && PITTED_URL="$url" PITTED_BIN="$bin" OUT_DIR="$out" \
  timeout 600 node --test --test-concurrency=1 explorer.test.mjs) > "$work/node.log" 2>&1 || status=$?
grep -vE "^\s+at " "$work/node.log" | grep -E "^(not )?ok |^# (tests|pass|fail)|redraw|error|Error|expected|actual" || true
[ "$status" = 0 ] || { echo "---- node output ----"; cat "$work/node.log"; }
kill "$server_pid" 2>/dev/null || true
wait "$server_pid" 2>/dev/null || true
server_pid=
step "server stopped; screenshots in web/tests/output/"
counts=$(node -e '
  try { const r = require(process.argv[1]); console.log(r.passed + " " + r.failed); }
  catch (e) { console.log(""); }' "$out/results.json")
if [ -z "$counts" ]; then
  passed=$(grep -cE "^ok " "$work/node.log" || true)
  failed=$(grep -cE "^not ok " "$work/node.log" || true)
else
  read -r passed failed <<< "$counts"
fi
if [ "$status" != 0 ] && [ "$failed" = 0 ]; then failed=1; fi
step "done"
echo "web: $passed passed, $failed failed"
[ "$status" = 0 ] && [ "$failed" = 0 ]
