// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Particle updates per second, natively. The simple update (gravity, the lecture's explicit Euler)
// reads and writes position and velocity, 24 bytes per particle: its bandwidth is printed as a
// counter (bytes_per_second) to compare with the machine's memory bandwidth (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <vector>

#include "kinema/core/task.h"
#include "kinema/particles/scene_json.h"
#include "kinema/particles/system.h"
#include "particles_fixtures.h"

using namespace kinema;
using namespace kinema::particles;

namespace {

void run_simple(benchmark::State& state, Integrator integrator) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  ParticleStore s = bench::gravity_store(n);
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

// The machine's limit for the simple update, measured in the same run: reading the six position and
// velocity columns (24 bytes per particle) and summing them, on 1 or 2 threads.
void MemoryReadLimit(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  ParticleStore s = bench::gravity_store(n);
  TaskSystem tasks(threads);
  const Kinematics k = s.kinematics();
  std::vector<double> partial(64, 0.0);
  for (auto _ : state) {
    tasks.parallel_for(n, n / static_cast<std::size_t>(threads), [&](std::size_t begin, std::size_t end) {
      float sum = 0.0F;
      for (std::size_t i = begin; i < end; ++i) sum += k.px[i] + k.py[i] + k.pz[i] + k.vx[i] + k.vy[i] + k.vz[i];
      partial[begin * 8 / n] += sum;
    });
    benchmark::DoNotOptimize(partial.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(n) * 24);
}
BENCHMARK(MemoryReadLimit)->Args({1 << 24, 1})->Args({1 << 24, 2});

// The limit for any in-place update of those columns: each of the six read and written back once
// (x += 1, the least work a pass can do), on 1 or 2 threads.
void MemoryUpdateLimit(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  ParticleStore s = bench::gravity_store(n);
  TaskSystem tasks(threads);
  const Kinematics k = s.kinematics();
  for (auto _ : state) {
    tasks.parallel_for(n, 32768, [&](std::size_t begin, std::size_t end) {
      for (float* c : {k.px, k.py, k.pz, k.vx, k.vy, k.vz}) {
        for (std::size_t i = begin; i < end; ++i) c[i] += 1.0F;
      }
    });
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(n) * 24);
}
BENCHMARK(MemoryUpdateLimit)->Args({1 << 24, 1})->Args({1 << 24, 2});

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
  bench::fountain_at_scale(scene.system, static_cast<int>(state.range(1)));
  scene.system.threads = static_cast<int>(state.range(0));
  auto system = ParticleSystem::create(scene.system).value();
  for (int i = 0; i < bench::kFountainWarmup; ++i) (void)system.step(scene.dt);
  std::int64_t stepped = 0;
  for (auto _ : state) {
    stepped += static_cast<std::int64_t>(system.store().size());
    (void)system.step(scene.dt);
  }
  state.SetItemsProcessed(stepped);
  state.counters["particles"] = static_cast<double>(system.store().size());
}
BENCHMARK(FountainStep)->Args({1, 30})->Args({2, 30})->Args({1, 150})->Args({2, 150});

}  // namespace

BENCHMARK_MAIN();
