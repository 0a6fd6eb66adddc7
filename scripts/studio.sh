#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# The main job: installs what is missing, builds native and wasm, and serves the browser studio on
# http://127.0.0.1:8080/ (KINEMA_PORT to change it) until interrupted.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
port="${KINEMA_PORT:-8080}"
echo
echo "Kinema studio: http://127.0.0.1:${port}/"
echo "(the curve editor: http://127.0.0.1:${port}/curves.html; Ctrl-C stops the server)"
cd web
exec node node_modules/vite/bin/vite.js preview --host 127.0.0.1 --port "$port" --strictPort
