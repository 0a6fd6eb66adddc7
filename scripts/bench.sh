#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# The curve benchmarks of docs/benchmarks.md, natively, in wasm and for the peer bezier-js, in one
# run. Builds first (installs nothing: run scripts/test.sh or scripts/studio.sh once before).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
cd web
node bench/curves.bench.mjs --native ../build/release/bench/kinema_curve_bench "$@"
echo
node bench/anim.bench.mjs --native ../build/release/bench/kinema_anim_bench "$@"
