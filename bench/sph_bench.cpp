// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Neighbour search: one build plus every point's neighbours within the radius, about 30 each (points
// uniformly random at the fluid's rest spacing s, radius 1.93 s). Each structure, nanoflann used
// directly (its own radiusSearch with pairs, sorted, leaf size 10), and a textbook counting-sort
// grid (the peer the issue measured at 1.1 s for 1 M points on one core) in the same run.
// "sorted" inputs are already in the grid's Z-curve order, as a fluid keeps its particles between
// steps; "shuffled" inputs are in random order (a fluid's first step).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <nanoflann.hpp>

#include "kinema/core/task.h"
#include "kinema/sph/fluid.h"
#include "kinema/sph/neighbours.h"

using namespace kinema;
using namespace kinema::sph;

namespace {

constexpr float kSpacing = 0.01F;
constexpr float kRadius = 1.93F * kSpacing;  // 4/3 pi (1.93)^3 = 30 neighbours

struct Cloud {
  std::vector<float> x, y, z;
  [[nodiscard]] PointSet points() const { return {x.data(), y.data(), z.data(), static_cast<std::uint32_t>(x.size())}; }
};

Cloud make_cloud(std::size_t n, bool sorted) {
  const float side = kSpacing * std::cbrt(static_cast<float>(n));
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(0.0F, side);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(u(rng));
    c.y.push_back(u(rng));
    c.z.push_back(u(rng));
  }
  if (sorted) {
    HashedGrid g;
    (void)g.build(c.points(), kRadius);
    Cloud s;
    for (const std::uint32_t i : g.z_order()) {
      s.x.push_back(c.x[i]);
      s.y.push_back(c.y[i]);
      s.z.push_back(c.z[i]);
    }
    return s;
  }
  return c;
}

const Cloud& cloud(std::size_t n, bool sorted) {
  static Cloud cache[2][2];
  static std::size_t cached_n[2][2] = {};
  const int a = n >= 1000000 ? 1 : 0;
  const int b = sorted ? 1 : 0;
  if (cached_n[a][b] != n) {
    cache[a][b] = make_cloud(n, sorted);
    cached_n[a][b] = n;
  }
  return cache[a][b];
}

void Structure(benchmark::State& state, NeighbourStructure kind, bool sorted) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const Cloud& c = cloud(n, sorted);
  TaskSystem tasks(threads);
  auto search = make_neighbour_search(kind);
  NeighbourLists lists;
  (void)search->build(c.points(), kRadius, &tasks);  // warm-up: buffers grow once, as in a simulation
  search->find_all(lists, &tasks);
  for (auto _ : state) {
    (void)search->build(c.points(), kRadius, &tasks);
    search->find_all(lists, &tasks);
    benchmark::DoNotOptimize(lists.total());
  }
  state.counters["neighbours"] = static_cast<double>(lists.total()) / static_cast<double>(n);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}

// nanoflann as its README shows it: radiusSearch into (index, distance) pairs, sorted, leaf size 10.
struct Adaptor {
  const Cloud* c;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return c->x.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const { return d == 0 ? c->x[i] : d == 1 ? c->y[i] : c->z[i]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};

void NanoflannDirect(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Cloud& c = cloud(n, true);
  Adaptor a{&c};
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3>;
  std::vector<std::pair<std::uint32_t, float>> matches;
  std::size_t total = 0;
  for (auto _ : state) {
    Tree tree(3, a, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float q[3] = {c.x[i], c.y[i], c.z[i]};
      total += tree.radiusSearch(q, kRadius * kRadius, matches, nanoflann::SearchParams()) - 1;
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["neighbours"] = static_cast<double>(total) / static_cast<double>(n);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}

// A textbook uniform grid: cells of the radius over the bounding box, points counting-sorted into
// them, then for each point the 27 cells around it, neighbours pushed into one vector per point.
void CountingSortGrid(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Cloud& c = cloud(n, true);
  std::vector<std::vector<std::uint32_t>> lists(n);
  std::size_t total = 0;
  for (auto _ : state) {
    float lo[3] = {c.x[0], c.y[0], c.z[0]};
    float hi[3] = {c.x[0], c.y[0], c.z[0]};
    for (std::size_t i = 0; i < n; ++i) {
      lo[0] = std::min(lo[0], c.x[i]);
      lo[1] = std::min(lo[1], c.y[i]);
      lo[2] = std::min(lo[2], c.z[i]);
      hi[0] = std::max(hi[0], c.x[i]);
      hi[1] = std::max(hi[1], c.y[i]);
      hi[2] = std::max(hi[2], c.z[i]);
    }
    int dim[3];
    for (int a = 0; a < 3; ++a) dim[a] = static_cast<int>((hi[a] - lo[a]) / kRadius) + 1;
    const auto cell_of = [&](float x, float y, float z, int out[3]) {
      out[0] = std::min(dim[0] - 1, static_cast<int>((x - lo[0]) / kRadius));
      out[1] = std::min(dim[1] - 1, static_cast<int>((y - lo[1]) / kRadius));
      out[2] = std::min(dim[2] - 1, static_cast<int>((z - lo[2]) / kRadius));
    };
    const std::size_t cells = static_cast<std::size_t>(dim[0]) * dim[1] * dim[2];
    std::vector<std::uint32_t> start(cells + 1, 0), sorted(n), cell(n);
    for (std::size_t i = 0; i < n; ++i) {
      int q[3];
      cell_of(c.x[i], c.y[i], c.z[i], q);
      cell[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(q[2]) * dim[1] + q[1]) * dim[0] + q[0]);
      ++start[cell[i] + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
    total = 0;
    const float r2 = kRadius * kRadius;
    for (std::size_t i = 0; i < n; ++i) {
      lists[i].clear();
      int q[3];
      cell_of(c.x[i], c.y[i], c.z[i], q);
      for (int z = std::max(0, q[2] - 1); z <= std::min(dim[2] - 1, q[2] + 1); ++z) {
        for (int y = std::max(0, q[1] - 1); y <= std::min(dim[1] - 1, q[1] + 1); ++y) {
          for (int x = std::max(0, q[0] - 1); x <= std::min(dim[0] - 1, q[0] + 1); ++x) {
            const std::size_t k = (static_cast<std::size_t>(z) * dim[1] + y) * dim[0] + x;
            for (std::uint32_t s = start[k]; s < start[k + 1]; ++s) {
              const std::uint32_t j = sorted[s];
              const float dx = c.x[i] - c.x[j], dy = c.y[i] - c.y[j], dz = c.z[i] - c.z[j];
              if (j != i && dx * dx + dy * dy + dz * dz < r2) lists[i].push_back(j);
            }
          }
        }
      }
      total += lists[i].size();
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["neighbours"] = static_cast<double>(total) / static_cast<double>(n);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}

void sizes(benchmark::internal::Benchmark* b) {
  for (const int n : {100000, 1000000}) {
    for (const int t : {1, 2}) b->Args({n, t});
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
}

}  // namespace

BENCHMARK_CAPTURE(Structure, grid_sorted, NeighbourStructure::HashedGrid, true)->Apply(sizes);
BENCHMARK_CAPTURE(Structure, grid_shuffled, NeighbourStructure::HashedGrid, false)->Apply(sizes);
BENCHMARK_CAPTURE(Structure, kdtree_sorted, NeighbourStructure::KdTree, true)->Apply(sizes);
BENCHMARK_CAPTURE(Structure, octree_sorted, NeighbourStructure::Octree, true)->Apply(sizes);
BENCHMARK(NanoflannDirect)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
BENCHMARK(CountingSortGrid)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

// What one parallel loop costs beyond its work: a loop of 10 chunks of 1024 trivial items (the size
// of the fluid's loops at the studio's 10 k particles), the pool's threads woken, the caller waiting
// for the last chunk. The fluid runs a few hundred such loops a step.
void ParallelForLatency(benchmark::State& state) {
  TaskSystem tasks(static_cast<int>(state.range(0)));
  std::vector<float> data(10240, 1.0F);
  for (auto _ : state) {
    tasks.parallel_for(data.size(), 1024, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) data[i] = data[i] * 0.5F + 0.5F;
    });
    benchmark::DoNotOptimize(data.data());
  }
}
BENCHMARK(ParallelForLatency)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMicrosecond)->UseRealTime();

// A solver step in a dam break: a column (square section, twice as high as wide) collapsing in a
// tank, the first 20 steps (the column at rest, its pressure building) run before timing; each
// iteration is one time step of the CFL condition. Reports particle-steps per second, the simulated
// seconds per wall second, the mean density error and iterations per step. Args: particles
// (approximately), threads, solver (0 DFSPH by conjugate gradients, 1 DFSPH by Jacobi as
// SPlisHSPlasH, 2 WCSPH Becker 2007, 3 DFSPH by conjugate gradients with Akinci 2013 surface
// tension's passes on, at a gamma too small to change the flow: their cost; 4 and 5 DFSPH by
// conjugate gradients and by Jacobi at SPlisHSPlasH's 0.01% density error).
void SolverStep(benchmark::State& state) {
  const auto wanted = static_cast<double>(state.range(0));
  FluidDesc d;
  d.particle_radius = 0.005F;
  d.threads = static_cast<int>(state.range(1));
  d.capacity = static_cast<std::uint32_t>(wanted * 1.2 + 1000);
  if (state.range(2) == 1) d.linear_solver = LinearSolver::Jacobi;
  if (state.range(2) == 2) d.solver = Solver::WcsphBecker2007;
  if (state.range(2) == 3) d.surface_tension = 1.0e-9F;  // the passes cost the same; the flow is unchanged
  if (state.range(2) == 4 || state.range(2) == 5) d.max_density_error = 1.0e-4F;
  if (state.range(2) == 5) d.linear_solver = LinearSolver::Jacobi;
  const float s = 2.0F * d.particle_radius;
  const int side = static_cast<int>(std::lround(std::cbrt(wanted / 2.0)));  // side x 2 side x side
  const float a = static_cast<float>(side) * s;
  auto fluid = Fluid::create(d);
  BoundaryDesc tank;
  tank.container = true;
  if (!fluid || !fluid->add_boundary(box_mesh(glm::vec3(0.0F), glm::vec3(4.0F * a, 2.5F * a, a)), tank) ||
      !fluid->add_block(glm::vec3(0.0F), glm::vec3(a, 2.0F * a, a))) {
    state.SkipWithError("could not build the scene");
    return;
  }
  for (int k = 0; k < 20; ++k) {
    if (!fluid->step()) {
      state.SkipWithError("the warm-up blew up");
      return;
    }
  }
  const double t0 = fluid->stats().time;
  double error = 0.0, iterations = 0.0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    if (!fluid->step()) {
      state.SkipWithError("the run blew up");
      return;
    }
    error += fluid->stats().density_error;
    iterations += fluid->stats().pressure_iterations + fluid->stats().divergence_iterations;
    ++steps;
  }
  const double n = fluid->size();
  state.counters["particles"] = n;
  state.counters["particle_steps_per_s"] = benchmark::Counter(n * static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["simulated_s_per_s"] = benchmark::Counter(fluid->stats().time - t0, benchmark::Counter::kIsRate);
  state.counters["density_error"] = error / static_cast<double>(std::max<std::int64_t>(steps, 1));
  state.counters["iterations"] = iterations / static_cast<double>(std::max<std::int64_t>(steps, 1));
}
BENCHMARK(SolverStep)
    ->ArgsProduct({{59000, 100000}, {1, 2}, {0, 1, 2}})
    ->Args({59000, 1, 3})
    ->Args({59000, 2, 3})
    ->Args({59000, 2, 4})
    ->Args({59000, 2, 5})
    ->Args({1000000, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

BENCHMARK_MAIN();
