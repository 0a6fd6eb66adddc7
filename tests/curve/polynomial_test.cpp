// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/polynomial.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinema::curve {
namespace {

// The lecture's examples: linear y = 1 + 2x, quadratic y = 1 - 2x + x^2, cubic y = -1 - 7/2 x + 3/2 x^3.
TEST(Polynomial, LecturesLinearExample) {
  const Polynomial p({1.0, 2.0});
  EXPECT_EQ(p.degree(), 1);
  EXPECT_EQ(p(0.0), 1.0);
  EXPECT_EQ(p(2.0), 5.0);
  const auto r = p.real_roots();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ((*r)[0], -0.5);
}

TEST(Polynomial, LecturesQuadraticExampleHasADoubleRootAtOne) {
  const Polynomial p({1.0, -2.0, 1.0});
  EXPECT_EQ(p.degree(), 2);
  EXPECT_EQ(p(3.0), 4.0);  // (3 - 1)^2
  const auto r = p.real_roots();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->size(), 1u);
  EXPECT_NEAR((*r)[0], 1.0, 1e-12);
}

TEST(Polynomial, LecturesCubicExampleHasThreeRealRoots) {
  const Polynomial p({-1.0, -3.5, 0.0, 1.5});
  EXPECT_EQ(p.degree(), 3);
  EXPECT_DOUBLE_EQ(p(2.0), -1.0 - 7.0 + 12.0);
  const auto r = p.real_roots();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->size(), 3u);  // discriminant of 3x^3 - 7x - 2 is positive
  for (double x : *r) EXPECT_NEAR(p(x), 0.0, 1e-13) << x;
  // The roots lie in the sign changes: p(-2) < 0 < p(-1), p(-1) > 0 > p(0), p(1) < 0 < p(2).
  EXPECT_GT((*r)[0], -2.0);
  EXPECT_LT((*r)[0], -1.0);
  EXPECT_GT((*r)[1], -1.0);
  EXPECT_LT((*r)[1], 0.0);
  EXPECT_GT((*r)[2], 1.0);
  EXPECT_LT((*r)[2], 2.0);
  const Polynomial d = p.derivative();
  EXPECT_EQ(d.coefficients(), (std::vector<double>{-3.5, 0.0, 4.5}));
}

TEST(Polynomial, DegreeIsTheHighestNonZeroCoefficient) {
  EXPECT_EQ(Polynomial({1.0, 2.0, 0.0, 0.0}).degree(), 1);
  EXPECT_EQ(Polynomial({0.0}).degree(), -1);
  EXPECT_EQ(Polynomial().degree(), -1);
  EXPECT_TRUE(Polynomial({0.0, 0.0}).real_roots()->empty());
}

TEST(Polynomial, CubicWithOneRealRootAndATripleRoot) {
  const auto one = Polynomial({1.0, 1.0, 0.0, 1.0}).real_roots();  // x^3 + x + 1
  ASSERT_EQ(one->size(), 1u);
  EXPECT_NEAR((*one)[0], -0.6823278038280193, 1e-14);
  const auto triple = Polynomial({-8.0, 12.0, -6.0, 1.0}).real_roots();  // (x - 2)^3
  ASSERT_EQ(triple->size(), 1u);
  EXPECT_NEAR((*triple)[0], 2.0, 1e-9);
}

TEST(Polynomial, RootsAboveCubicAreAnError) {
  const auto r = Polynomial({1.0, 0.0, 0.0, 0.0, 1.0}).real_roots();
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("degree 4"), std::string::npos);
}

TEST(Polynomial, InterpolationRecoversTheCubicThroughFourOfItsPoints) {
  const Polynomial p({-1.0, -3.5, 0.0, 1.5});
  std::vector<Vec2> pts;
  for (double x : {-2.0, -0.5, 1.0, 3.0}) pts.push_back({x, p(x)});
  const auto q = Polynomial::interpolate(pts);
  ASSERT_TRUE(q);
  ASSERT_EQ(q->coefficients().size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(q->coefficients()[i], p.coefficients()[i], 1e-12);
}

TEST(Polynomial, LeastSquaresFitOfALineThroughNoisyPoints) {
  std::vector<Vec2> pts{{0, 1.1}, {1, 2.8}, {2, 5.2}, {3, 6.9}};
  const auto q = Polynomial::fit(pts, 1);
  ASSERT_TRUE(q);
  // By hand: Sxy = 9.9, Sxx = 5, so slope = 1.98 and intercept = 4 - 1.98 * 1.5 = 1.03.
  EXPECT_NEAR(q->coefficients()[0], 1.03, 1e-12);
  EXPECT_NEAR(q->coefficients()[1], 1.98, 1e-12);
  EXPECT_FALSE(Polynomial::fit(pts, 4));
  EXPECT_FALSE(Polynomial::interpolate(std::vector<Vec2>{{1, 1}, {1, 2}}));
}

}  // namespace
}  // namespace kinema::curve
