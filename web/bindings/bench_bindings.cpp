// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Hot loops for the wasm benchmarks (web/bench/curves.bench.mjs): each runs a fixed amount of work
// inside wasm and returns a checksum so that nothing is optimised away; JavaScript times the call.
// The fixtures are those of the native benchmarks (bench/curve_fixtures.h).
#include <emscripten/bind.h>

#include <vector>

#include "anim_fixtures.h"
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

// Key-frame sampling of the 1000-track clip (bench/anim_fixtures.h): `frames` forward updates at
// 60 fps (kind 0 linear, 1 cubic, 2 slerp), or `frames` random seeks.
const anim::Clip& anim_clip(int kind) {
  static const anim::Clip linear = bench::benchmark_clip(anim::Interpolation::Linear);
  static const anim::Clip cubic = bench::benchmark_clip(anim::Interpolation::CatmullRom);
  static const anim::Clip slerp = bench::benchmark_clip(anim::Interpolation::Linear, anim::ValueType::Rotation);
  return kind == 0 ? linear : (kind == 1 ? cubic : slerp);
}

double anim_forward(int kind, int frames) {
  const anim::Clip& clip = anim_clip(kind);
  static anim::ClipCursor cursor;
  std::vector<float> out(clip.value_count());
  static double t = 0.0;
  double s = 0.0;
  for (int f = 0; f < frames; ++f) {
    clip.sample(t, cursor, out);
    s += out[static_cast<std::size_t>(f) % out.size()];
    t += 1.0 / 60.0;
    if (t > bench::kClipEnd) t -= bench::kClipEnd;
  }
  return s;
}

double anim_seek(int kind, int count) {
  const anim::Clip& clip = anim_clip(kind);
  static const std::vector<double> times = bench::random_times(4096);
  std::vector<float> out(clip.value_count());
  double s = 0.0;
  for (int i = 0; i < count; ++i) {
    clip.sample(times[static_cast<std::size_t>(i) & 4095], out);
    s += out[static_cast<std::size_t>(i) % out.size()];
  }
  return s;
}

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_bench) {
  emscripten::constant("benchAnimTracks", bench::kTracks);
  emscripten::function("benchAnimForward", &anim_forward);
  emscripten::function("benchAnimSeek", &anim_seek);
  emscripten::constant("benchBatchSize", static_cast<int>(bench::kBatch));
  emscripten::function("benchBezierBatch", &bezier_batch);
  emscripten::function("benchBezierOneByOne", &bezier_one_by_one);
  emscripten::function("benchCatmullRomBatch", &catmull_rom_batch);
  emscripten::function("benchBSplineBatch", &bspline_batch);
  emscripten::function("benchBezierArcLength", &bezier_arc_length);
}

}  // namespace kinema::web
