// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/arc_length.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "curve/test_curves.h"
#include "kinema/curve/bezier.h"
#include "kinema/core/random.h"
#include "kinema/curve/catmull_rom.h"

namespace kinema::curve {
namespace {

// A circle of radius r traversed with a non-uniform speed: u -> angle u^2 (pi/2) for u in [0, 1].
struct QuarterCircle {
  double r = 2.0;
  Domain domain() const { return {0.0, 1.0}; }
  Vec2 evaluate(double u) const {
    const double a = u * u * std::numbers::pi / 2.0;
    return {r * std::cos(a), r * std::sin(a)};
  }
  Vec2 derivative(double u) const {
    const double a = u * u * std::numbers::pi / 2.0, da = u * std::numbers::pi;
    return {-r * std::sin(a) * da, r * std::cos(a) * da};
  }
};

TEST(ArcLength, QuarterCircleHasLengthPiROverTwo) {
  EXPECT_NEAR(arc_length(QuarterCircle{}), std::numbers::pi, 1e-12);
}

TEST(ArcLengthTable, GivesConstantSpeedTravel) {
  const ArcLengthTable<QuarterCircle> table(QuarterCircle{}, 16);
  EXPECT_NEAR(table.length(), std::numbers::pi, 1e-12);
  for (double f = 0.0; f <= 1.0; f += 0.05) {
    // Exact answer: the angle is f pi/2, so u = sqrt(f).
    EXPECT_NEAR(table.parameter_at_fraction(f), std::sqrt(f), 1e-9) << f;
    EXPECT_NEAR(table.length_at(table.parameter_at_fraction(f)), f * table.length(), 1e-10);
  }
}

TEST(ArcLengthTable, EqualStepsInLengthAreEqualStepsAlongTheCurve) {
  const auto p = testing::lecture_bezier_points();
  const ArcLengthTable<CubicBezier<2>> table(CubicBezier<2>(p[0], p[1], p[2], p[3]));
  const int steps = 1000;
  std::vector<double> chords;
  Vec2 prev = table.point_at_fraction(0.0);
  for (int i = 1; i <= steps; ++i) {
    const Vec2 q = table.point_at_fraction(static_cast<double>(i) / steps);
    chords.push_back(glm::length(q - prev));
    prev = q;
  }
  const double step = table.length() / steps;
  for (double c : chords) EXPECT_NEAR(c, step, 1e-3 * step);
  EXPECT_EQ(table.parameter_at_fraction(0.0), 0.0);
  EXPECT_EQ(table.parameter_at_fraction(1.0), 1.0);
}

// Random cubics, some with near-cusps, against a reference summed over 64 panels at 1e-14. The
// cubic of the second test made an earlier integrator stop 3e-6 off at a requested 1e-9: its speed
// dips from about 60 to 1.3, and the whole-interval and half-interval rules agreed by accident.
TEST(ArcLength, MeetsTheRequestedToleranceOnRandomCubics) {
  Pcg32 rng(99, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Vec2> p;
    for (int i = 0; i < 4; ++i) p.push_back({rng.uniform(-10, 10), rng.uniform(-10, 10)});
    const CubicBezier<2> c(p[0], p[1], p[2], p[3]);
    double reference = 0.0;
    for (int k = 0; k < 64; ++k) reference += arc_length(c, k / 64.0, (k + 1) / 64.0, 1e-14);
    ASSERT_NEAR(c.arc_length(1e-6), reference, 1e-6 * reference) << "trial " << trial;
    ASSERT_NEAR(c.arc_length(1e-9), reference, 1e-9 * reference) << "trial " << trial;
    ASSERT_NEAR(arc_length(c, 1e-6), reference, 1e-6 * reference) << "trial " << trial;
  }
}

TEST(ArcLength, CubicWithASharpBendInItsSpeed) {
  // The length by a 2e7-segment polyline in long double: 22.0605735183382.
  const CubicBezier<2> c(Vec2(1.0535719083730921, -3.7272076597097659), Vec2(-2.6876778327415103, 2.6903333146467432),
                         Vec2(9.942724873968551, 7.0114837037389428), Vec2(-9.7907003361071716, -8.5534919163767249));
  EXPECT_NEAR(c.arc_length(1e-9), 22.0605735183382, 1e-9 * 22.06);
  EXPECT_NEAR(arc_length(c, 1e-9), 22.0605735183382, 1e-9 * 22.06);
}

TEST(ArcLength, CubicWithACusp) {
  // (0,0) (1,1) (0,1) (1,0) has a cusp at u = 0.5 (its speed vanishes there); a 4e6-segment polyline
  // gives 1.82842712475, which is 2 sqrt 2 - 1 to the digits shown.
  const CubicBezier<2> c(Vec2(0, 0), Vec2(1, 1), Vec2(0, 1), Vec2(1, 0));
  const double expected = 2.0 * std::sqrt(2.0) - 1.0;
  EXPECT_NEAR(glm::length(c.derivative(0.5)), 0.0, 1e-15);
  EXPECT_NEAR(c.arc_length(1e-6), expected, 1e-6 * expected);
  EXPECT_NEAR(c.arc_length(1e-9), expected, 1e-9 * expected);
  EXPECT_NEAR(arc_length(c, 1e-9), expected, 1e-9 * expected);
}

TEST(ArcLength, OfACurveWhoseSpeedOverflowsIsInfiniteAtOnce) {
  // Finite control points whose speed squared overflows: the length is not finite, and the
  // integrator says so without splitting every panel to its depth limit.
  const auto c = BezierCurve<2>::create({{0, 0}, {1e300, -1e300}, {-1e300, 1e300}, {1, 1}});
  ASSERT_TRUE(c);
  EXPECT_FALSE(std::isfinite(c->arc_length()));
  const CubicBezier<2> fast(Vec2(0, 0), Vec2(1e300, -1e300), Vec2(-1e300, 1e300), Vec2(1, 1));
  EXPECT_FALSE(std::isfinite(fast.arc_length()));
}

TEST(ArcLength, SplineLengthIsTheSumOfItsSegments) {
  const auto c = CatmullRomSpline<2>::create(testing::zigzag(), 0.5);
  double sum = 0.0;
  for (std::size_t i = 0; i < c->segment_count(); ++i) sum += c->segment(i).arc_length();
  EXPECT_NEAR(arc_length(*c), sum, 1e-9 * sum);
}

}  // namespace
}  // namespace kinema::curve
