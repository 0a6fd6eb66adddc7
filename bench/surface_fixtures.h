// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The surface benchmarks' particles, shared by the native benchmark (bench/surface_bench.cpp) and the
// wasm one (web/bindings/bench_bindings.cpp): n particles on a lattice of spacing 2r (r = 5 mm), each
// jittered by up to 0.3 r from a fixed seed, in a column twice as high as it is wide.
#include <cmath>
#include <cstddef>
#include <vector>

#include "kinema/core/random.h"

namespace kinema::bench {

inline constexpr float kSurfaceRadius = 0.005F;

struct ParticleColumn {
  std::vector<float> x, y, z;
};

inline ParticleColumn particle_column(std::size_t n) {
  const float r = kSurfaceRadius;
  const auto side = static_cast<std::size_t>(std::cbrt(static_cast<double>(n) / 2.0));
  ParticleColumn col;
  Pcg32 rng(11);
  const auto jitter = [&] { return 0.3F * r * static_cast<float>(rng.uniform(-1.0, 1.0)); };
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = static_cast<float>(i % side), b = static_cast<float>((i / side) % side), c = static_cast<float>(i / (side * side));
    col.x.push_back(2.0F * r * a + jitter());
    col.z.push_back(2.0F * r * b + jitter());
    col.y.push_back(2.0F * r * c + jitter());
  }
  return col;
}

}  // namespace kinema::bench
