// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Curve evaluation and arc length, natively. Each benchmark reports items per second (points or
// curves); the per-item time is 1 / rate. The curves and parameters match web/bindings/
// bench_bindings.cpp so that native and wasm numbers describe the same work.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "kinema/curve/bezier.h"
#include "kinema/curve/bspline.h"
#include "kinema/curve/catmull_rom.h"

using namespace kinema;
using namespace kinema::curve;

namespace {

const CubicBezier<2> kCubic(Vec2(100, 260), Vec2(160, 85), Vec2(255, 345), Vec2(404, 260));

std::vector<Vec2> bench_points() {
  std::vector<Vec2> p;
  for (int i = 0; i < 16; ++i) p.push_back({i * 10.0, (i % 3) * 7.0 - (i % 5) * 3.0});
  return p;
}

std::vector<double> uniform_params(std::size_t n, double begin, double end) {
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = begin + (end - begin) * static_cast<double>(i) / static_cast<double>(n - 1);
  return u;
}

void CubicBezierBatch(benchmark::State& state) {
  const auto u = uniform_params(static_cast<std::size_t>(state.range(0)), 0.0, 1.0);
  std::vector<Vec2> out(u.size());
  for (auto _ : state) {
    kCubic.evaluate(u, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(CubicBezierBatch)->Arg(1024)->Arg(65536);

void CubicBezierOneByOne(benchmark::State& state) {
  const auto u = uniform_params(1024, 0.0, 1.0);
  for (auto _ : state) {
    for (double x : u) benchmark::DoNotOptimize(kCubic.evaluate(x));
  }
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(CubicBezierOneByOne);

void BezierDeCasteljauOneByOne(benchmark::State& state) {
  const auto c = *BezierCurve<2>::create({{100, 260}, {160, 85}, {255, 345}, {404, 260}});
  const auto u = uniform_params(1024, 0.0, 1.0);
  for (auto _ : state) {
    for (double x : u) benchmark::DoNotOptimize(c.evaluate(x));
  }
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BezierDeCasteljauOneByOne);

void CatmullRomBatch(benchmark::State& state) {
  const auto c = *CatmullRomSpline<2>::create(bench_points(), 0.5);
  const auto u = uniform_params(1024, c.domain().begin, c.domain().end);
  std::vector<Vec2> out(u.size());
  for (auto _ : state) {
    c.evaluate(u, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(CatmullRomBatch);

void UniformCubicBSplineBatch(benchmark::State& state) {
  const auto c = *BSpline<2>::uniform(3, bench_points());
  const auto u = uniform_params(1024, c.domain().begin, c.domain().end);
  std::vector<Vec2> out(u.size());
  for (auto _ : state) {
    c.evaluate(u, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(UniformCubicBSplineBatch);

// Arc length of the lecture's cubic to a relative tolerance; the counter rel_error is the error
// actually achieved against a 1e-14 reference.
void CubicBezierArcLength(benchmark::State& state) {
  const double tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  const double reference = kCubic.arc_length(1e-14);
  double length = 0.0;
  for (auto _ : state) {
    length = kCubic.arc_length(tol);
    benchmark::DoNotOptimize(length);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rel_error"] = std::abs(length - reference) / reference;
}
BENCHMARK(CubicBezierArcLength)->Arg(6)->Arg(9);

}  // namespace

BENCHMARK_MAIN();
