#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# Builds the libFuzzer targets (the sanitize preset: clang, ASan+UBSan) and runs them for SECONDS in all (default 30;
# two thirds to the animation readers (clips, glTF, IK chains, BVH, bone maps), a third to the particle and fluid scene, OBJ and PLY readers)
# over seed corpora: the shipped clips, the shared glTF samples, the shipped scenes, the shipped PLY and a small OBJ
# (copied into build/fuzz/ with the reader byte in front, never into the project).
# Exits non-zero on a crash, leaving the crashing input in build/fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
if command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_DIR="${CCACHE_DIR:-$PWD/build/ccache}"
fi
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize --target kinema_anim_fuzz kinema_particles_fuzz >/dev/null
corpus=build/fuzz/corpus
mkdir -p "$corpus"
seed() {  # seed KIND FILE: the file with the reader byte in front
  { printf "\\x$(printf %02x "$1")"; cat "$2"; } >"$corpus/$(basename "$2").$1"
}
for f in scenes/clips/*.json; do seed 0 "$f"; done
for f in scenes/ik/*.json; do seed 3 "$f"; done
# BVH: a small capture with every kind of block, and the first 60 kB of the shared CMU walk.
printf '\x04HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 1 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n\tJOINT Knee\n\t{\n\t\tOFFSET 0 -0.5 0\n\t\tCHANNELS 1 Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -0.5 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: .5\n0 0 0 0 0 0 90\n1 2 3 10 20 30 -45\n' >"$corpus/small.bvh.4"
seed 5 scenes/mocap/riggedfigure.bone-map.json
# A Live Link Face take: the header and two rows (a subset of the columns).
printf '\x06Timecode,BlendShapeCount,EyeBlinkLeft,JawOpen,HeadYaw\n19:52:12:02.357,3,0.25,0.5,-0.1\n19:52:12:03.357,3,0.3,0.75,0\n' >"$corpus/take.csv.6"
# Markers: a CSV with a missing marker, and the same as JSON.
printf '\x07time,jaw.x,jaw.y,jaw.z,nose.x,nose.y,nose.z\n0,0.01,-0.08,0.09,0,0.02,0.11\n0.04,0.01,-0.081,0.09,,,\n' >"$corpus/markers.csv.7"
printf '\x08{"format": "kinema-markers", "version": 1, "markers": ["jaw", "nose"], "frames": [{"time": 0, "positions": [[0.01, -0.08, 0.09], null]}]}' >"$corpus/markers.json.8"
if [ -f ../shared/data/bvh/cmu_01_01.bvh ]; then { printf '\x04'; head -c 60000 ../shared/data/bvh/cmu_01_01.bvh; } >"$corpus/cmu_head.bvh.4"; fi
shared=../shared/data/gltf
if [ -d "$shared" ]; then
  # Self-contained .gltf seeds: the small sample files with their buffer inlined as a data URI.
  for f in "$shared"/AnimatedCube/AnimatedCube.gltf "$shared"/InterpolationTest/InterpolationTest.gltf "$shared"/AnimatedMorphCube/AnimatedMorphCube.gltf \
           "$shared"/SimpleSkin/SimpleSkin.gltf "$shared"/RiggedSimple/RiggedSimple.gltf; do
    dir=$(dirname "$f")
    node -e '
      const fs = require("fs"), path = require("path");
      const [file, out] = process.argv.slice(1);
      const j = JSON.parse(fs.readFileSync(file, "utf8"));
      for (const b of j.buffers) b.uri = "data:application/octet-stream;base64," + fs.readFileSync(path.join(path.dirname(file), b.uri)).toString("base64");
      delete j.images; delete j.textures; delete j.samplers;
      for (const m of j.materials ?? []) delete m.pbrMetallicRoughness?.baseColorTexture;
      fs.writeFileSync(out, "\x01" + JSON.stringify(j));' "$f" "$corpus/$(basename "$f").1"
  done
fi
particles=build/fuzz/particles-corpus
mkdir -p "$particles"
for f in scenes/*.json; do
  case "$f" in
    scenes/fluid-*) { printf '\x03'; cat "$f"; } >"$particles/$(basename "$f").3" ;;
    *) { printf '\x00'; cat "$f"; } >"$particles/$(basename "$f").0" ;;
  esac
done
for f in scenes/meshes/*.ply; do { printf '\x02'; cat "$f"; } >"$particles/$(basename "$f").2"; done
printf '\x01v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf -5 -4 -1\nf 1/1/1 2/2/2 5//3\n' >"$particles/quad.obj.1"
cd build/fuzz
../sanitize/tests/fuzz/kinema_anim_fuzz -max_total_time="$((seconds * 2 / 3))" -max_len=65536 -timeout=10 -print_final_stats=1 corpus 2>&1 | tail -n 12
../sanitize/tests/fuzz/kinema_particles_fuzz -max_total_time="$((seconds - seconds * 2 / 3))" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 particles-corpus 2>&1 | tail -n 12
