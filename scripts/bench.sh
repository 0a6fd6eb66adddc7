#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# The benchmarks of docs/benchmarks.md (curves, key-frame animation, particles), natively, in wasm and for the peers, in one
# run. Builds first (installs nothing: run scripts/test.sh or scripts/studio.sh once before).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
cd web
node bench/curves.bench.mjs --native ../build/release/bench/kinema_curve_bench "$@"
echo
node bench/anim.bench.mjs --native ../build/release/bench/kinema_anim_bench "$@"
echo
# The no-SIMD wasm build exists for this comparison only.
cmake --preset wasm-nosimd >/dev/null
cmake --build build/wasm-nosimd --target kinema_web >/dev/null
node bench/particles.bench.mjs --native ../build/release/bench/kinema_particles_bench --nosimd ../build/wasm-nosimd/web/kinema_web.mjs --chromium "$@"
