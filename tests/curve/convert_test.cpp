// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/convert.h"

#include <gtest/gtest.h>

#include "curve/test_curves.h"
#include "kinema/curve/bspline.h"
#include "kinema/curve/catmull_rom.h"

namespace kinema::curve {
namespace {

using testing::expect_near;

template <class A, class B>
void expect_same_curve(const A& a, const B& b, double tol) {
  for (double u = 0.0; u <= 1.0; u += 1.0 / 32) {
    expect_near<3>(a.evaluate(u), b.evaluate(u), tol, "position");
    expect_near<3>(a.derivative(u), b.derivative(u), tol, "derivative");
  }
}

const CubicBezier<3> kBezier(Vec3(0, 0, 0), Vec3(1, 2, 0.5), Vec3(3, -1, 2), Vec3(4, 1, 1));

TEST(Convert, HermiteAndBezierRoundTrip) {
  const HermiteSegment<3> h = to_hermite(kBezier);
  expect_same_curve(h, kBezier, 1e-12);
  const CubicBezier<3> back = to_bezier(h);
  for (int i = 0; i < 4; ++i) expect_near<3>(back.control_points()[static_cast<std::size_t>(i)], kBezier.control_points()[static_cast<std::size_t>(i)], 1e-14);
}

TEST(Convert, UniformBSplineAndBezierRoundTrip) {
  const auto q = bezier_to_uniform_bspline(kBezier);
  const CubicBezier<3> back = uniform_bspline_to_bezier<3>(q[0], q[1], q[2], q[3]);
  expect_same_curve(back, kBezier, 1e-12);
  // The B-spline with those four control points traces the same segment over its one span [3, 4].
  const auto b = BSpline<3>::uniform(3, {q[0], q[1], q[2], q[3]});
  ASSERT_TRUE(b);
  for (double u = 0.0; u <= 1.0; u += 0.125) expect_near<3>(b->evaluate(3.0 + u), kBezier.evaluate(u), 1e-12);
}

TEST(Convert, UniformCatmullRomAndBezierRoundTrip) {
  const auto p = bezier_to_catmull_rom(kBezier);
  const HermiteSegment<3> h = catmull_rom_to_hermite<3>(p[0], p[1], p[2], p[3], 0.0);
  expect_same_curve(h, kBezier, 1e-12);
  expect_near<3>(h.m0, (p[2] - p[0]) / 2.0, 1e-14);  // the classic uniform tangent
}

TEST(Convert, CatmullRomSegmentEqualsTheSplinesMiddleSegment) {
  const std::vector<Vec3> pts{{0, 0, 0}, {1, 2, 0}, {3, 2, 1}, {4, 0, 1}};
  for (double alpha : {0.0, 0.5, 1.0}) {
    const auto spline = CatmullRomSpline<3>::create(pts, alpha);
    const HermiteSegment<3> h = catmull_rom_to_hermite<3>(pts[0], pts[1], pts[2], pts[3], alpha);
    for (double u = 0.0; u <= 1.0; u += 0.1) expect_near<3>(spline->evaluate(1.0 + u), h.evaluate(u), 1e-12);
  }
}

}  // namespace
}  // namespace kinema::curve
