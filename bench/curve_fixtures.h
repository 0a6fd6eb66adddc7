// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The curves and parameters of the curve benchmarks, shared by the native benchmarks
// (bench/curve_bench.cpp) and the wasm ones (web/bindings/bench_bindings.cpp), so that both measure
// the same work.
#include <cstddef>
#include <vector>

#include "kinema/curve/bezier.h"
#include "kinema/curve/bspline.h"
#include "kinema/curve/catmull_rom.h"

namespace kinema::bench {

/// The lecture's cubic: p0 = (100, 260), p1 = (160, 85), p2 = (255, 345), p3 = (404, 260).
inline const curve::CubicBezier<2> kLectureCubic(Vec2(100, 260), Vec2(160, 85), Vec2(255, 345), Vec2(404, 260));

/// Batches are this many parameters.
inline constexpr std::size_t kBatch = 1024;

/// 16 points of a zig-zag, for the Catmull-Rom and B-spline benchmarks.
inline std::vector<Vec2> spline_points() {
  std::vector<Vec2> p;
  for (int i = 0; i < 16; ++i) p.push_back({i * 10.0, (i % 3) * 7.0 - (i % 5) * 3.0});
  return p;
}

/// The centripetal Catmull-Rom spline through spline_points().
inline curve::CatmullRomSpline<2> catmull_rom() { return *curve::CatmullRomSpline<2>::create(spline_points(), 0.5); }

/// The uniform cubic B-spline of spline_points().
inline curve::BSpline<2> uniform_bspline() { return *curve::BSpline<2>::uniform(3, spline_points()); }

/// n increasing parameters spread evenly over a curve's domain, both ends included.
inline std::vector<double> uniform_params(curve::Domain d, std::size_t n = kBatch) {
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = d.at_fraction(static_cast<double>(i) / static_cast<double>(n - 1));
  return u;
}

}  // namespace kinema::bench
