// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Surface extraction (docs/benchmarks.md, "Fluid surfaces"):
//   MarchingCubesSphere/N: a sphere's signed distance (radius 0.4 of the box) sampled on N^3 nodes,
//     meshed at 0; the grid is built once, outside the timing (issue 6's peer: VTK's flying edges
//     on the same grid, about 25 ms at 128^3 on one thread on these machines).
//   ParticleSurface/N/T/V: N particles on a lattice of spacing 2r (r = 5 mm) jittered by up to 0.3 r, a
//     column twice as high as it is wide, to a Zhu-Bridson surface at voxel V / 10 r and R = 4r on T
//     threads: sampling, marching cubes and welding (the peer: OpenVDB's particles to level set plus
//     volumeToMesh, about 0.4-0.5 s per 100 k particles on one thread).
//   VtkFlyingEdgesSphere, VtkMarchingCubesSphere, OpenVdbParticleSurface: the peers on the same
//     input, where libvtk9-dev and libopenvdb-dev are installed and the build has -DKINEMA_BENCH_PEERS=ON.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "kinema/core/random.h"
#include "kinema/core/task.h"
#include "kinema/surface/marching_cubes.h"
#include "kinema/surface/particle_surface.h"
#include "surface_fixtures.h"
#include "surface_peers.h"

namespace {

using namespace kinema;

surface::ScalarGrid sphere(int n) {
  surface::ScalarGrid g;
  g.dims = glm::ivec3(n);
  g.spacing = 1.0F / static_cast<float>(n - 1);
  g.values.resize(static_cast<std::size_t>(n) * n * n);
  const glm::vec3 c(0.5F, 0.49F, 0.51F);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) g.values[static_cast<std::size_t>(i + n * (j + n * k))] = glm::length(g.spacing * glm::vec3(i, j, k) - c) - 0.4F;
    }
  }
  return g;
}

void MarchingCubesSphere(benchmark::State& state) {
  const auto g = sphere(static_cast<int>(state.range(0)));
  TaskSystem tasks(static_cast<int>(state.range(1)));
  std::size_t triangles = 0, vertices = 0;
  for (auto _ : state) {
    auto mesh = surface::marching_cubes(g, 0.0F, &tasks);
    triangles = mesh->triangles.size();
    vertices = mesh->positions.size();
    benchmark::DoNotOptimize(mesh);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(MarchingCubesSphere)->Args({128, 1})->Args({128, 2})->Args({256, 1})->Args({256, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

constexpr float kRadius = bench::kSurfaceRadius;

void particle_surface_bench(benchmark::State& state, surface::FieldKind field) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bench::ParticleColumn col = bench::particle_column(n);
  const auto &x = col.x, &y = col.y, &z = col.z;
  surface::ParticleSurfaceDesc d;
  d.particle_radius = kRadius;
  d.voxel = 0.1F * static_cast<float>(state.range(2)) * kRadius;
  d.field = field;
  TaskSystem tasks(static_cast<int>(state.range(1)));
  std::size_t triangles = 0, vertices = 0;
  surface::ParticleSurfaceStats stats;
  for (auto _ : state) {
    auto mesh = surface::particle_surface(x, y, z, d, &tasks, &stats);
    triangles = mesh->triangles.size();
    vertices = mesh->positions.size();
    benchmark::DoNotOptimize(mesh);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["blocks"] = stats.blocks;                 // sampled in all
  state.counters["held_blocks"] = stats.peak_held_blocks;  // the most held at once
  state.counters["particles_per_second"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
void ParticleSurface(benchmark::State& state) { particle_surface_bench(state, surface::FieldKind::ZhuBridson2005); }
// Yu and Turk's kernels: a covariance and eigenvectors per particle from its neighbours within 2R
// (about 270 at rest), and ellipsoids up to 2.5 R long to splat.
void AnisotropicParticleSurface(benchmark::State& state) { particle_surface_bench(state, surface::FieldKind::AnisotropicYuTurk2013); }
BENCHMARK(AnisotropicParticleSurface)->Args({100000, 1, 10})->Args({100000, 2, 10})->Args({1000000, 2, 10})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(ParticleSurface)
    ->Args({100000, 1, 10})->Args({100000, 2, 10})->Args({100000, 1, 20})->Args({100000, 2, 20})
    ->Args({1000000, 1, 10})->Args({1000000, 2, 10})->Args({1000000, 1, 20})->Args({1000000, 2, 20})->Unit(benchmark::kMillisecond)->UseRealTime();

#if KINEMA_BENCH_VTK
template <bool Flying>
void VtkSphere(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto g = sphere(n);
  bench::VtkSurface vtk(g.values, n, g.spacing, Flying, static_cast<int>(state.range(1)));
  bench::PeerMesh mesh;
  for (auto _ : state) mesh = vtk.run();
  state.counters["triangles"] = static_cast<double>(mesh.triangles);
  state.counters["vertices"] = static_cast<double>(mesh.vertices);
}
void VtkFlyingEdgesSphere(benchmark::State& state) { VtkSphere<true>(state); }
void VtkMarchingCubesSphere(benchmark::State& state) { VtkSphere<false>(state); }
BENCHMARK(VtkFlyingEdgesSphere)->Args({128, 1})->Args({128, 2})->Args({256, 1})->Args({256, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(VtkMarchingCubesSphere)->Args({128, 1})->Args({256, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

#if KINEMA_BENCH_OPENVDB
// Spheres of radius range(2) / 10 r on a lattice of voxel range(3) / 10 r: 2r (the particle spacing) at
// voxel r (Kinema's default), and 3r at voxel 2r (OpenVDB rasterises no sphere under 1.5 voxels).
void OpenVdbParticleSurface(benchmark::State& state) {
  const bench::ParticleColumn col = bench::particle_column(static_cast<std::size_t>(state.range(0)));
  const float radius = 0.1F * static_cast<float>(state.range(2)) * kRadius, voxel = 0.1F * static_cast<float>(state.range(3)) * kRadius;
  bench::PeerMesh mesh;
  for (auto _ : state) mesh = bench::openvdb_particle_surface(col.x, col.y, col.z, radius, voxel, static_cast<int>(state.range(1)));
  state.counters["triangles"] = static_cast<double>(mesh.triangles);
  state.counters["vertices"] = static_cast<double>(mesh.vertices);
  state.counters["particles_per_second"] = benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(OpenVdbParticleSurface)
    ->Args({100000, 1, 20, 10})->Args({100000, 2, 20, 10})->Args({100000, 1, 30, 20})->Args({100000, 2, 30, 20})
    ->Args({1000000, 1, 20, 10})->Args({1000000, 2, 20, 10})->Args({1000000, 1, 30, 20})->Args({1000000, 2, 30, 20})->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
