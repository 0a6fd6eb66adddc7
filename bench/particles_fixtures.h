// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The particle benchmarks' fixtures, shared by the native benchmarks (bench/particles_bench.cpp)
// and the wasm ones (web/bindings/bench_bindings.cpp, web/bench/particles.bench.mjs), so the rows
// of docs/benchmarks.md measure the same work.
#include <cstddef>

#include "kinema/particles/system.h"

namespace kinema::bench {

/// n particles at rest at the origin with velocities 0 to 9.6 m/s upward (the simple update's input).
inline particles::ParticleStore gravity_store(std::size_t n) {
  particles::ParticleStore s = particles::ParticleStore::create(n).value();
  s.spawn(n);
  auto vy = s.column(particles::Column::VelocityY);
  for (std::size_t i = 0; i < n; ++i) vy[i] = static_cast<float>(i % 97) * 0.1F;
  return s;
}

/// The fountain scene (scenes/fountain.json) at `scale` times its rate: about 6.6 k x scale live
/// particles at its steady state (197 k at 30, 985 k at 150), after kFountainWarmup steps.
inline void fountain_at_scale(particles::SystemDesc& d, int scale = 30) {
  d.capacity = static_cast<std::size_t>(6700) * static_cast<std::size_t>(scale);
  d.emitters[0].rate *= static_cast<float>(scale);
}
inline constexpr int kFountainWarmup = 150;

}  // namespace kinema::bench
