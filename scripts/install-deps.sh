#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Installs what a fresh Debian 12 machine lacks to build, test and serve Kinema: Debian's packages
# (compilers, Emscripten, Chromium, the C++ libraries) and the web package's npm dependencies from
# the committed lock file. Installs nothing that is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build ccache git
  libglm-dev nlohmann-json3-dev libexpected-dev libcli11-dev
  googletest libgtest-dev libbenchmark-dev libtinygltf-dev libnanoflann-dev libfast-float-dev
  clang libclang-rt-14-dev
  emscripten node-acorn
  chromium
)
# Node.js 20 or newer (Vite 8 needs it): keep the machine's own node where there is one.
command -v node >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "kinema: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The web package: exactly the versions of web/package-lock.json.
if [ ! -d web/node_modules ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  echo "kinema: npm ci in web/"
  (cd web && npm ci --no-audit --no-fund --loglevel=error)
fi
