#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Builds everything the studio and the tests need: the wasm build first (unit tests under node, and
# the studio's module, copied to web/src/generated/), then the native release build (the kinema
# tool, tests, benchmarks), then the studio with Vite (web/dist/).
set -euo pipefail
cd "$(dirname "$0")/.."
export NODE_PATH=/usr/share/nodejs   # Emscripten's tools need node's acorn from Debian
if command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache
  export CCACHE_DIR="${CCACHE_DIR:-$PWD/build/ccache}"
fi

cmake --preset wasm >/dev/null
cmake --build --preset wasm
cmake --preset wasm-threads >/dev/null
cmake --build --preset wasm-threads
cmake --preset release >/dev/null
cmake --build --preset release
(cd web && npx tsc --noEmit && npx vite build --logLevel error)
echo "kinema: built build/release (native), build/wasm and build/wasm-threads (WebAssembly) and web/dist (studio)"
