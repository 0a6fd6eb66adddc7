// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Particle updates per second, natively. The simple update (gravity, the lecture's explicit Euler)
// reads and writes position and velocity, 24 bytes per particle: its bandwidth is printed as a
// counter (bytes_per_second) to compare with the machine's memory bandwidth (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include "kinema/core/task.h"
#include "kinema/particles/scene_json.h"
#include "kinema/particles/system.h"

using namespace kinema;
using namespace kinema::particles;

namespace {

ParticleStore filled(std::size_t n) {
  ParticleStore s = ParticleStore::create(n).value();
  s.spawn(n);
  auto vy = s.column(Column::VelocityY);
  for (std::size_t i = 0; i < n; ++i) vy[i] = static_cast<float>(i % 97) * 0.1F;
  return s;
}

void run_simple(benchmark::State& state, Integrator integrator) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  ParticleStore s = filled(n);
  TaskSystem tasks(threads);
  Forces f;
  for (auto _ : state) {
    integrate(s, f, integrator, 1.0F / 60.0F, 1, threads > 1 ? &tasks : nullptr);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  // Position and velocity read and written, and the age; mass read.
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(n) * 24);
}

void GravityExplicitEuler(benchmark::State& s) { run_simple(s, Integrator::ExplicitEuler); }
void GravitySemiImplicitEuler(benchmark::State& s) { run_simple(s, Integrator::SemiImplicitEuler); }
void GravityRk4(benchmark::State& s) { run_simple(s, Integrator::Rk4); }
// 2^24 particles (about 470 MB of columns) do not fit any cache: the memory-bandwidth case.
BENCHMARK(GravityExplicitEuler)->Args({1 << 24, 1})->Args({1 << 24, 2})->Args({1 << 20, 1})->Args({1 << 20, 2})->Args({1 << 16, 1});
BENCHMARK(GravitySemiImplicitEuler)->Args({1 << 20, 1});
BENCHMARK(GravityRk4)->Args({1 << 20, 1});

// The fountain scene (scenes/fountain.json) at its steady state: emission, drag, a collision plane,
// expiry; items are live particles stepped.
void FountainStep(benchmark::State& state) {
  auto scene = read_scene_file(KINEMA_SOURCE_DIR "/scenes/fountain.json").value();
  scene.system.capacity = 200000;
  scene.system.threads = static_cast<int>(state.range(0));
  scene.system.emitters[0].rate *= 30.0F;
  auto system = ParticleSystem::create(scene.system).value();
  for (int i = 0; i < 150; ++i) (void)system.step(scene.dt);
  std::int64_t stepped = 0;
  for (auto _ : state) {
    stepped += static_cast<std::int64_t>(system.store().size());
    (void)system.step(scene.dt);
  }
  state.SetItemsProcessed(stepped);
  state.counters["particles"] = static_cast<double>(system.store().size());
}
BENCHMARK(FountainStep)->Arg(1)->Arg(2);

}  // namespace

BENCHMARK_MAIN();
