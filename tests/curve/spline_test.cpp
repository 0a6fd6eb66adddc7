// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/spline.h"

#include <gtest/gtest.h>

#include "curve/test_curves.h"

namespace kinema::curve {
namespace {

using testing::expect_near;
using testing::zigzag;

// Claimed continuity equals measured continuity, for every builder and every requested level.
TEST(BezierSpline, ContinuityClaimedEqualsContinuityMeasured) {
  const auto pts = zigzag();
  for (Continuity c : {Continuity::kC0, Continuity::kC1, Continuity::kC2}) {
    const auto s = interpolating_spline<2>(pts, c);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->claimed_continuity(), c);
    EXPECT_EQ(weakest(measure_continuity(*s)), c) << to_string(c);
    for (std::size_t i = 0; i < pts.size(); ++i) expect_near<2>(s->evaluate(static_cast<double>(i)), pts[i], 1e-12);
  }
  const std::vector<Vec2> polygon{{0, 0}, {1, 2}, {2, 2}, {3, 0}, {5, 1}, {5, 3}, {6, 4}};
  for (Continuity c : {Continuity::kC0, Continuity::kC1, Continuity::kC2}) {
    const auto s = cubic_bezier_spline<2>(polygon, c);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->claimed_continuity(), c);
    EXPECT_EQ(weakest(measure_continuity(*s)), c) << to_string(c);
  }
}

TEST(BezierSpline, MeasuresTheGapsAtAKink) {
  // The polygon's joint b3 = (3, 0) has handles (2, 2) and (5, 1): not collinear, a kink.
  const std::vector<Vec2> polygon{{0, 0}, {1, 2}, {2, 2}, {3, 0}, {5, 1}, {5, 3}, {6, 4}};
  const auto s = cubic_bezier_spline<2>(polygon, Continuity::kC0);
  const auto j = measure_continuity(*s);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].u, 1.0);
  EXPECT_EQ(j[0].position_gap, 0.0);
  // Incoming tangent 3 (b3 - b2) = (3, -6), outgoing 3 (b4 - b3) = (6, 3).
  EXPECT_NEAR(j[0].tangent_gap, glm::length(Vec2(3, -6) - Vec2(6, 3)), 1e-12);
  EXPECT_FALSE(j[0].g1);
  EXPECT_EQ(j[0].achieved, Continuity::kC0);
}

TEST(BezierSpline, C1MirrorsTheOutgoingHandle) {
  const std::vector<Vec2> polygon{{0, 0}, {1, 2}, {2, 2}, {3, 0}, {5, 1}, {5, 3}, {6, 4}};
  const auto s = cubic_bezier_spline<2>(polygon, Continuity::kC1);
  expect_near<2>(s->segment(1).control_points()[1], {4, -2}, 1e-15);  // 2 (3, 0) - (2, 2)
}

TEST(BezierSpline, NaturalSplineHasZeroCurvatureAtItsEnds) {
  const auto s = interpolating_spline<2>(zigzag(), Continuity::kC2);
  expect_near<2>(s->second_derivative(0.0), {0, 0}, 1e-12);
  expect_near<2>(s->second_derivative(static_cast<double>(zigzag().size() - 1)), {0, 0}, 1e-12);
}

TEST(BezierSpline, HermiteSplineWithBrokenTangentsClaimsC0) {
  const std::vector<Vec2> p{{0, 0}, {1, 1}, {2, 0}};
  const std::vector<Vec2> in{{1, 0}, {1, 0}, {1, 0}}, out{{1, 0}, {0, 1}, {1, 0}};
  const auto broken = hermite_spline<2>(p, in, out);
  EXPECT_EQ(broken->claimed_continuity(), Continuity::kC0);
  EXPECT_EQ(weakest(measure_continuity(*broken)), Continuity::kC0);
  const auto smooth = hermite_spline<2>(p, in);
  EXPECT_EQ(smooth->claimed_continuity(), Continuity::kC1);
  EXPECT_GE(static_cast<int>(weakest(measure_continuity(*smooth))), 1);
  EXPECT_FALSE(hermite_spline<2>(p, std::vector<Vec2>{{1, 0}}));
}

TEST(BezierSpline, RejectsAControlPolygonOfTheWrongLength) {
  const auto s = cubic_bezier_spline<2>(std::vector<Vec2>{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}}, Continuity::kC0);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("3k + 1"), std::string::npos);
}

TEST(BezierSpline, EvaluatesOverNonUniformBreakpoints) {
  std::vector<BezierCurve<2>> segs{*BezierCurve<2>::create({{0, 0}, {1, 0}}), *BezierCurve<2>::create({{1, 0}, {1, 3}})};
  const auto s = BezierSpline<2>::create(segs, {0.0, 2.0, 5.0}, Continuity::kC0);
  ASSERT_TRUE(s);
  expect_near<2>(s->evaluate(1.0), {0.5, 0}, 1e-15);
  expect_near<2>(s->derivative(1.0), {0.5, 0}, 1e-15);  // 1 unit over 2 parameter units
  expect_near<2>(s->evaluate(3.5), {1, 1.5}, 1e-15);
  EXPECT_FALSE(BezierSpline<2>::create(segs, {0.0, 2.0, 2.0}, Continuity::kC0));
}

}  // namespace
}  // namespace kinema::curve
