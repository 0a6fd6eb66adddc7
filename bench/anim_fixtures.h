// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The animation benchmark's clip, shared by the native benchmark (bench/anim_bench.cpp) and the wasm
// one (web/bindings/bench_bindings.cpp): 1000 vec3 tracks of 100 keys over 9.9 s (keys 0.1 s apart),
// random values from a seeded generator; web/bench/anim.bench.mjs builds the same shape for three.js.
#include <vector>

#include "kinema/anim/clip.h"
#include "kinema/core/random.h"

namespace kinema::bench {

inline constexpr int kTracks = 1000;
inline constexpr int kKeys = 100;
inline constexpr double kKeyStep = 0.1;
inline constexpr double kClipEnd = (kKeys - 1) * kKeyStep;

/// The clip, with every key interpolated by `mode` (Linear, CatmullRom for a cubic, ...), of type
/// `type` (Vec3, or Rotation for slerp).
inline anim::Clip benchmark_clip(anim::Interpolation mode, anim::ValueType type = anim::ValueType::Vec3) {
  Pcg32 rng(1000);
  anim::RawClip raw;
  raw.name = "bench";
  const int comps = type == anim::ValueType::Rotation ? 4 : 3;
  for (int i = 0; i < kTracks; ++i) {
    anim::RawChannel ch;
    ch.target = {"node" + std::to_string(i), i, type == anim::ValueType::Rotation ? "rotation" : "translation"};
    ch.track.type = type;
    for (int k = 0; k < kKeys; ++k) {
      anim::RawKey key;
      key.time = k * kKeyStep;
      key.interpolation = mode;
      for (int c = 0; c < comps; ++c) key.value.push_back(rng.uniform(-1.0, 1.0));
      ch.track.keys.push_back(std::move(key));
    }
    raw.channels.push_back(std::move(ch));
  }
  return anim::Clip::build(raw).value();
}

/// Random seek times over the clip, seeded.
inline std::vector<double> random_times(std::size_t n) {
  Pcg32 rng(77);
  std::vector<double> t(n);
  for (auto& x : t) x = rng.uniform(0.0, kClipEnd);
  return t;
}

}  // namespace kinema::bench
