// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/bspline.h"

#include <gtest/gtest.h>

#include "curve/test_curves.h"
#include "kinema/curve/convert.h"

namespace kinema::curve {
namespace {

using testing::expect_near;
using testing::zigzag;

TEST(BSpline, BasisIsAPartitionOfUnityOverTheDomain) {
  const std::vector<double> knots{0, 0, 0, 1, 2, 2, 3.5, 5, 5, 5};  // degree 2, 7 points, a double knot
  std::vector<Vec2> pts(7, Vec2(0.0));
  const auto b = BSpline<2>::create(2, pts, knots);
  ASSERT_TRUE(b);
  std::vector<double> w(7);
  for (double u = 0.0; u <= 5.0; u += 0.05) {
    b->basis(u, w);
    double sum = 0.0;
    for (double x : w) {
      EXPECT_GE(x, -1e-15);
      sum += x;
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << u;
  }
}

TEST(BSpline, UniformCubicSegmentsMatchTheirBezierConversion) {
  const auto pts = zigzag();
  const auto b = BSpline<2>::uniform(3, pts);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->domain().begin, 3.0);
  EXPECT_EQ(b->domain().end, 6.0);
  for (std::size_t s = 0; s + 3 < pts.size(); ++s) {
    const auto bez = uniform_bspline_to_bezier<2>(pts[s], pts[s + 1], pts[s + 2], pts[s + 3]);
    for (double u = 0.0; u <= 1.0; u += 0.125) expect_near<2>(b->evaluate(3.0 + s + u), bez.evaluate(u), 1e-12);
  }
}

TEST(BSpline, ClampedCurveStartsAndEndsAtItsEndPoints) {
  const auto pts = zigzag();
  for (int p : {1, 2, 3, 4, 5}) {
    const auto b = BSpline<2>::clamped(p, pts);
    ASSERT_TRUE(b) << b.error().message;
    expect_near<2>(b->evaluate(b->domain().begin), pts.front(), 1e-14);
    expect_near<2>(b->evaluate(b->domain().end), pts.back(), 1e-14);
  }
}

TEST(BSpline, DegreeOneIsThePolylineThroughItsPoints) {
  const auto pts = zigzag();
  const auto b = BSpline<2>::clamped(1, pts);
  for (std::size_t i = 0; i < pts.size(); ++i) expect_near<2>(b->evaluate(static_cast<double>(i)), pts[i], 1e-14);
  expect_near<2>(b->evaluate(0.5), 0.5 * (pts[0] + pts[1]), 1e-14);
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
  const auto b = BSpline<2>::create(3, zigzag(), {0, 0, 0, 0, 1, 2.5, 4, 4, 4, 4});
  ASSERT_TRUE(b);
  for (double u = 0.05; u < 4.0; u += 0.1) {
    expect_near<2>(b->derivative(u), testing::central_difference([&](double x) { return b->evaluate(x); }, u), 1e-6);
    expect_near<2>(b->second_derivative(u),
                   testing::central_difference([&](double x) { return b->derivative(x); }, u), 1e-5);
  }
}

TEST(BSpline, KnotInsertionKeepsTheShape) {
  const auto b = BSpline<2>::uniform(3, zigzag());
  auto c = b->insert_knot(4.3);
  ASSERT_TRUE(c);
  c = c->insert_knot(4.3);
  c = c->insert_knot(5.0);
  EXPECT_EQ(c->control_points().size(), zigzag().size() + 3);
  for (double u = 3.0; u <= 6.0; u += 0.05) expect_near<2>(c->evaluate(u), b->evaluate(u), 1e-12);
  EXPECT_FALSE(b->insert_knot(7.0));
}

TEST(BSpline, ConvertsExactlyToBezierSegmentsAndClaimsItsContinuity) {
  const auto uniform = BSpline<2>::uniform(3, zigzag());
  const auto s = uniform->to_bezier_spline();
  EXPECT_EQ(s.segment_count(), 3u);
  EXPECT_EQ(s.claimed_continuity(), Continuity::kC2);
  for (double u = 3.0; u <= 6.0; u += 0.05) expect_near<2>(s.evaluate(u), uniform->evaluate(u), 1e-12);
  EXPECT_EQ(weakest(measure_continuity(s)), Continuity::kC2);
  // A double knot in a cubic drops the continuity there to C1, and measurement sees it.
  const auto doubled = BSpline<2>::create(3, zigzag(), {0, 1, 2, 3, 4, 4, 5, 6, 7, 8});
  const auto sd = doubled->to_bezier_spline();
  EXPECT_EQ(sd.claimed_continuity(), Continuity::kC1);
  EXPECT_EQ(weakest(measure_continuity(sd)), Continuity::kC1);
  for (double u = 3.0; u <= 6.0; u += 0.05) expect_near<2>(sd.evaluate(u), doubled->evaluate(u), 1e-12);
}

TEST(BSpline, RejectsBadKnotVectors) {
  const auto unsorted = BSpline<2>::create(2, zigzag(), {0, 1, 2, 3, 5, 4, 6, 7, 8});
  ASSERT_FALSE(unsorted);
  EXPECT_NE(unsorted.error().message.find("knot 5"), std::string::npos) << unsorted.error().message;
  const auto count = BSpline<2>::create(2, zigzag(), {0, 1, 2});
  ASSERT_FALSE(count);
  EXPECT_NE(count.error().message.find("needs 9 knots"), std::string::npos) << count.error().message;
  EXPECT_FALSE(BSpline<2>::uniform(6, zigzag()));  // 6 points cannot make degree 6
  EXPECT_FALSE(BSpline<2>::uniform(0, zigzag()));
}

}  // namespace
}  // namespace kinema::curve
