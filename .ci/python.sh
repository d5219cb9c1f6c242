#!/usr/bin/env bash
# CI step for the Python package (crates/pitted-py, issue 6), called by .ci/run.
#
# Creates a virtual environment (python3 -m venv), installs maturin, numpy, pytest and mitsuba,
# builds and installs the package with `pip install ./crates/pitted-py`, builds the CLI (the tests
# compare against `target/debug/pitted`), and runs pytest. Fails on any test failure and when
# pytest collects nothing (exit code 5). Prints pytest's summary line last.
#
# Environment:
#   PITTED_PY_VENV    where the venv lives (default crates/pitted-py/.venv-ci; reused when
#                     present, PITTED_PY_FRESH=1 recreates it)
#   DRJIT_LIBLLVM_PATH  libLLVM for Mitsuba's llvm_ad_rgb variant (default: newest found; the
#                     llvm tests are skipped, with the reason, when none works)
#   PITTED_CI_APT_LLVM=0  do not try `apt-get install libllvm19` when llvm_ad_rgb does not work
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PY_CRATE="$ROOT/crates/pitted-py"
VENV="${PITTED_PY_VENV:-$PY_CRATE/.venv-ci}"
START=$SECONDS
export PYTHONDONTWRITEBYTECODE=1 PIP_DISABLE_PIP_VERSION_CHECK=1

step() { echo "== python: $* ($((SECONDS - START)) s)"; }

PYTHON="${PYTHON:-python3}"
"$PYTHON" -c 'import sys; assert sys.version_info >= (3, 9), sys.version' \
  || { echo "python: need Python >= 3.9"; exit 1; }

if [[ "${PITTED_PY_FRESH:-0}" == 1 ]]; then rm -rf "$VENV"; fi
if [[ ! -x "$VENV/bin/python" ]]; then
  step "creating virtual environment $VENV"
  "$PYTHON" -m venv "$VENV"
fi
VPY="$VENV/bin/python"
export PATH="$VENV/bin:$PATH"  # maturin's build backend runs `maturin` from PATH

step "pip install maturin numpy pytest mitsuba"
"$VPY" -m pip install -q --upgrade pip
"$VPY" -m pip install -q "maturin>=1.5,<2" numpy pytest "mitsuba>=3.6"

step "pip install ./crates/pitted-py (release build of the extension)"
# maturin is in the venv already: no build isolation (saves fetching it again).
"$VPY" -m pip install -q --no-build-isolation --force-reinstall --no-deps ./crates/pitted-py

step "cargo build -p pitted-cli (reference values and messages)"
cargo build -q -p pitted-cli
export PITTED_CLI="$ROOT/target/debug/pitted"

# Mitsuba's LLVM variants need a libLLVM that Dr.Jit 1.x can drive (LLVM 14 and 15 abort with
# "Cannot select: fmaximum"): use the newest one found; if it fails the probe, try libllvm19 from apt.
newest_llvm() {
  ls /usr/lib/x86_64-linux-gnu/libLLVM-*.so* /usr/lib/aarch64-linux-gnu/libLLVM-*.so* \
     /usr/lib64/libLLVM-*.so* /usr/lib/libLLVM-*.so* 2>/dev/null \
    | sed -E 's/.*libLLVM-([0-9]+).*/\1 &/' | sort -n | tail -1 | cut -d' ' -f2
}
llvm_works() { "$VPY" "$PY_CRATE/tests/llvm_probe.py" >/dev/null 2>&1; }
if [[ -z "${DRJIT_LIBLLVM_PATH:-}" ]]; then
  lib="$(newest_llvm || true)"
  if [[ -n "$lib" ]]; then export DRJIT_LIBLLVM_PATH="$lib"; fi
  if ! llvm_works && [[ "${PITTED_CI_APT_LLVM:-1}" == 1 ]] && [[ "$(id -u)" == 0 ]] \
     && command -v apt-get >/dev/null; then
    step "llvm_ad_rgb unusable with ${DRJIT_LIBLLVM_PATH:-the default libLLVM}: apt-get install libllvm19"
    (timeout 180 apt-get update -qq && DEBIAN_FRONTEND=noninteractive timeout 180 \
       apt-get install -y -qq libllvm19) >/dev/null 2>&1 || echo "python: apt-get install libllvm19 failed"
    lib="$(newest_llvm || true)"
    if [[ -n "$lib" ]]; then export DRJIT_LIBLLVM_PATH="$lib"; fi
  fi
fi
if llvm_works; then llvm_state="works"; else llvm_state="unusable: its tests will be skipped"; fi
echo "python: llvm_ad_rgb $llvm_state (DRJIT_LIBLLVM_PATH=${DRJIT_LIBLLVM_PATH:-unset})"

step "pytest"
LOG="$(mktemp)"
set +e
(cd "$PY_CRATE" && timeout 900 "$VPY" -m pytest tests -q -rs -p no:cacheprovider) 2>&1 | tee "$LOG"
rc=${PIPESTATUS[0]}
set -e
summary="$(grep -E '(passed|failed|error|no tests ran)' "$LOG" | tail -1)"
rm -f "$LOG"
echo "== python: done in $((SECONDS - START)) s"
if [[ $rc -eq 5 ]]; then
  echo "python: FAILED: pytest collected no tests"
  exit 1
fi
if [[ $rc -ne 0 ]]; then
  echo "python: FAILED (pytest exit $rc): $summary"
  exit 1
fi
echo "python: $summary"
