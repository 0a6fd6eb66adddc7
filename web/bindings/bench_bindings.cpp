// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Hot loops for the wasm benchmarks (web/bench/curves.bench.mjs): each runs a fixed amount of work
// inside wasm and returns a checksum so that nothing is optimised away; JavaScript times the call.
// The curves and parameters are the ones bench/curve_bench.cpp uses natively.
#include <emscripten/bind.h>

#include <vector>

#include "kinema/curve/bezier.h"
#include "kinema/curve/bspline.h"
#include "kinema/curve/catmull_rom.h"

namespace kinema::web {
namespace {

const curve::CubicBezier<2> kCubic(Vec2(100, 260), Vec2(160, 85), Vec2(255, 345), Vec2(404, 260));

std::vector<Vec2> bench_points() {
  std::vector<Vec2> p;
  for (int i = 0; i < 16; ++i) p.push_back({i * 10.0, (i % 3) * 7.0 - (i % 5) * 3.0});
  return p;
}

std::vector<double> uniform_params(int n, double begin, double end) {
  std::vector<double> u(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) u[static_cast<std::size_t>(i)] = begin + (end - begin) * i / (n - 1);
  return u;
}

double checksum(const std::vector<Vec2>& out) {
  double s = 0.0;
  for (const auto& p : out) s += p.x + p.y;
  return s;
}

double bezier_batch(int n, int reps) {
  const auto u = uniform_params(n, 0.0, 1.0);
  std::vector<Vec2> out(u.size());
  double s = 0.0;
  for (int r = 0; r < reps; ++r) {
    kCubic.evaluate(u, out);
    s += out[static_cast<std::size_t>(r % n)].x;
  }
  return s + checksum(out);
}

double bezier_single(int n, int reps) {
  const auto u = uniform_params(n, 0.0, 1.0);
  double s = 0.0;
  for (int r = 0; r < reps; ++r)
    for (double x : u) {
      const Vec2 p = kCubic.evaluate(x);
      s += p.x + p.y;
    }
  return s;
}

double catmull_rom_batch(int n, int reps) {
  const auto c = *curve::CatmullRomSpline<2>::create(bench_points(), 0.5);
  const auto u = uniform_params(n, c.domain().begin, c.domain().end);
  std::vector<Vec2> out(u.size());
  double s = 0.0;
  for (int r = 0; r < reps; ++r) {
    c.evaluate(u, out);
    s += out[static_cast<std::size_t>(r % n)].x;
  }
  return s + checksum(out);
}

double bspline_batch(int n, int reps) {
  const auto c = *curve::BSpline<2>::uniform(3, bench_points());
  const auto u = uniform_params(n, c.domain().begin, c.domain().end);
  std::vector<Vec2> out(u.size());
  double s = 0.0;
  for (int r = 0; r < reps; ++r) {
    c.evaluate(u, out);
    s += out[static_cast<std::size_t>(r % n)].x;
  }
  return s + checksum(out);
}

double bezier_arc_length(int count, double rel_tol) {
  double s = 0.0;
  for (int i = 0; i < count; ++i) s += kCubic.arc_length(rel_tol);
  return s;
}

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_bench) {
  emscripten::function("benchBezierBatch", &bezier_batch);
  emscripten::function("benchBezierSingle", &bezier_single);
  emscripten::function("benchCatmullRomBatch", &catmull_rom_batch);
  emscripten::function("benchBSplineBatch", &bspline_batch);
  emscripten::function("benchBezierArcLength", &bezier_arc_length);
}

}  // namespace kinema::web
