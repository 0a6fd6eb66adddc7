#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Every test there is: installs what is missing, builds, then runs the C++ unit tests natively, under
# AddressSanitizer and UndefinedBehaviorSanitizer, and compiled to wasm under node; the command-line
# tests and the native/wasm identity test; a libFuzzer run over the file readers; the binding tests
# in node; and the browser tests in headless Chromium. Ends with one summary line, "summary: N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh || exit 1
bash scripts/build.sh || { echo "summary: 0 passed, 1 failed (the build failed)"; exit 1; }
echo "   (installing and building: ${SECONDS} s)"
export NODE_PATH=/usr/share/nodejs
if command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_DIR="${CCACHE_DIR:-$PWD/build/ccache}"
fi

passed=0
failed=0
log=$(mktemp)
# took: the seconds since the last call (each suite's time, printed after its result).
mark=$SECONDS
took() { echo "   ($((SECONDS - mark)) s)"; mark=$SECONDS; }

# ctest_suite NAME PRESET: runs a test preset and adds its counts.
ctest_suite() {
  echo "== $1"
  ctest --preset "$2" 2>&1 | tee "$log" | grep -E "tests passed|Failed|\*\*\*" || true
  local line total bad
  line=$(grep -E "tests passed, [0-9]+ tests? failed out of [0-9]+" "$log" | tail -n 1)
  if [ -z "$line" ]; then
    echo "$1: ctest printed no result"
    failed=$((failed + 1))
    return
  fi
  bad=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$line")
  total=$(sed -E 's/.* failed out of ([0-9]+).*/\1/' <<<"$line")
  passed=$((passed + total - bad))
  failed=$((failed + bad))
  took
}

# node_suite NAME FILE...: runs node's test runner and adds its counts.
node_suite() {
  local name=$1
  shift
  echo "== $name"
  (cd web && node --test --test-concurrency=1 "$@") >"$log" 2>&1
  grep -E "^not ok|^# (pass|fail)" "$log" || true
  local p f
  p=$(grep -E "^# pass [0-9]+" "$log" | awk '{print $3}' | tail -n 1)
  f=$(grep -E "^# fail [0-9]+" "$log" | awk '{print $3}' | tail -n 1)
  if [ -z "$p" ] || [ -z "$f" ]; then
    cat "$log"
    echo "$name: the test runner printed no result"
    failed=$((failed + 1))
    return
  fi
  [ "$f" = 0 ] || cat "$log"
  passed=$((passed + p))
  failed=$((failed + f))
  took
}

ctest_suite "C++ unit tests in wasm under node" wasm
ctest_suite "C++ unit tests, command line and native/wasm identity (native)" release
echo "== building the sanitizer preset (clang: the tests and the fuzz targets)"
if cmake --preset sanitize >/dev/null && cmake --build --preset sanitize >"$log" 2>&1; then
  ctest_suite "C++ unit tests under ASan and UBSan" sanitize
else
  tail -n 30 "$log"
  echo "the sanitizer build failed"
  failed=$((failed + 1))
fi
echo "== fuzzing the file readers: glTF, JSON clips, particle scenes, OBJ (libFuzzer, 30 s)"
if bash scripts/fuzz.sh 30 >"$log" 2>&1; then
  grep -E "Done [0-9]+ runs" "$log" || true
  passed=$((passed + 1))
else
  tail -n 40 "$log"
  echo "the fuzzer found a crash (input left in build/fuzz/)"
  failed=$((failed + 1))
fi
took
node_suite "binding tests (node)" tests/bindings.test.mjs tests/anim-bindings.test.mjs tests/skeleton-bindings.test.mjs tests/mocap-bindings.test.mjs tests/mocap-peers.test.mjs tests/morph-bindings.test.mjs
node_suite "browser tests (headless Chromium)" tests/browser.test.mjs
rm -f "$log"

echo
echo "summary: ${passed} passed, ${failed} failed"
[ "$failed" -eq 0 ]
