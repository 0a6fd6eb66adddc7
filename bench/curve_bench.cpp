// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Curve evaluation and arc length, natively. Each benchmark reports items per second (points or
// curves); the per-item time is 1 / rate. The wasm side runs the same fixtures
// (bench/curve_fixtures.h) in web/bindings/bench_bindings.cpp.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "curve_fixtures.h"

using namespace kinema;
using namespace kinema::curve;
using kinema::bench::kLectureCubic;

namespace {

// A batch evaluation of `curve` over its domain.
template <class Curve>
void run_batch(benchmark::State& state, const Curve& curve, std::size_t n) {
  const auto u = bench::uniform_params(curve.domain(), n);
  std::vector<Vec2> out(u.size());
  for (auto _ : state) {
    curve.evaluate(u, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}

// Point by point evaluation of `curve` over its domain.
template <class Curve>
void run_one_by_one(benchmark::State& state, const Curve& curve) {
  const auto u = bench::uniform_params(curve.domain());
  for (auto _ : state) {
    for (double x : u) benchmark::DoNotOptimize(curve.evaluate(x));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(u.size()));
}

void CubicBezierBatch(benchmark::State& state) { run_batch(state, kLectureCubic, static_cast<std::size_t>(state.range(0))); }
BENCHMARK(CubicBezierBatch)->Arg(1024)->Arg(65536);

void CubicBezierOneByOne(benchmark::State& state) { run_one_by_one(state, kLectureCubic); }
BENCHMARK(CubicBezierOneByOne);

void BezierDeCasteljauOneByOne(benchmark::State& state) { run_one_by_one(state, kLectureCubic.to_bezier()); }
BENCHMARK(BezierDeCasteljauOneByOne);

void CatmullRomBatch(benchmark::State& state) { run_batch(state, bench::catmull_rom(), bench::kBatch); }
BENCHMARK(CatmullRomBatch);

void UniformCubicBSplineBatch(benchmark::State& state) { run_batch(state, bench::uniform_bspline(), bench::kBatch); }
BENCHMARK(UniformCubicBSplineBatch);

void UniformCubicBSplineDeBoorOneByOne(benchmark::State& state) { run_one_by_one(state, bench::uniform_bspline()); }
BENCHMARK(UniformCubicBSplineDeBoorOneByOne);

// Arc length of the lecture's cubic to a relative tolerance 10^-range; the counter rel_error is
// the error actually achieved against a 1e-14 reference.
void CubicBezierArcLength(benchmark::State& state) {
  const double tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  const double reference = kLectureCubic.arc_length(1e-14);
  double length = 0.0;
  for (auto _ : state) {
    length = kLectureCubic.arc_length(tol);
    benchmark::DoNotOptimize(length);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rel_error"] = std::abs(length - reference) / reference;
}
BENCHMARK(CubicBezierArcLength)->Arg(6)->Arg(9);

}  // namespace

BENCHMARK_MAIN();
