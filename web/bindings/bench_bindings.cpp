// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Hot loops for the wasm benchmarks (web/bench/curves.bench.mjs): each runs a fixed amount of work
// inside wasm and returns a checksum so that nothing is optimised away; JavaScript times the call.
// The fixtures are those of the native benchmarks (bench/curve_fixtures.h).
#include <emscripten/bind.h>

#include <vector>

#include "curve_fixtures.h"

namespace kinema::web {
namespace {

using bench::kLectureCubic;

// `reps` batch evaluations of `curve` over its domain.
template <class Curve>
double batch(const Curve& curve, int reps) {
  const auto u = bench::uniform_params(curve.domain());
  std::vector<Vec2> out(u.size());
  double s = 0.0;
  for (int r = 0; r < reps; ++r) {
    curve.evaluate(u, out);
    s += out[static_cast<std::size_t>(r) % out.size()].x;
  }
  for (const auto& p : out) s += p.x + p.y;
  return s;
}

double bezier_batch(int reps) { return batch(kLectureCubic, reps); }
double catmull_rom_batch(int reps) { return batch(bench::catmull_rom(), reps); }
double bspline_batch(int reps) { return batch(bench::uniform_bspline(), reps); }

double bezier_one_by_one(int reps) {
  const auto u = bench::uniform_params(kLectureCubic.domain());
  double s = 0.0;
  for (int r = 0; r < reps; ++r)
    for (double x : u) {
      const Vec2 p = kLectureCubic.evaluate(x);
      s += p.x + p.y;
    }
  return s;
}

double bezier_arc_length(int count, double rel_tol) {
  double s = 0.0;
  for (int i = 0; i < count; ++i) s += kLectureCubic.arc_length(rel_tol);
  return s;
}

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_bench) {
  emscripten::constant("benchBatchSize", static_cast<int>(bench::kBatch));
  emscripten::function("benchBezierBatch", &bezier_batch);
  emscripten::function("benchBezierOneByOne", &bezier_one_by_one);
  emscripten::function("benchCatmullRomBatch", &catmull_rom_batch);
  emscripten::function("benchBSplineBatch", &bspline_batch);
  emscripten::function("benchBezierArcLength", &bezier_arc_length);
}

}  // namespace kinema::web
