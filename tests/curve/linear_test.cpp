// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/linear.h"

#include <gtest/gtest.h>

#include "curve/test_curves.h"

namespace kinema::curve {
namespace {

// The lecture: a ball keyed at t = 0 to (2, 4) and at t = 1 to (3, 0), at t = 0.6.
// Its x step, X = 2*(1-0.6)/1.0 + 3*(0.6-0)/1.0 = 0.8 + 1.8 = 2.6, is reproduced exactly. Its y step,
// Y = 4*(1-0.6)/1.0 + 0*(0.6-0)/1.0, equals 1.6; the lecture writes "= 2.4 + 0.0 = 2.4", an
// arithmetic slip (2.4 = 4 * 0.6 weights the keys the wrong way round; y must fall from 4 toward 0,
// and at t = 0.6 it is 60% of the way there). See docs/curves.md.
TEST(LerpKeys, ReproducesTheLecturesBall) {
  const Vec2 p = lerp_keys(0.0, Vec2(2, 4), 1.0, Vec2(3, 0), 0.6);
  EXPECT_NEAR(p.x, 2.6, 1e-15);
  EXPECT_NEAR(p.y, 1.6, 1e-15);
  EXPECT_DOUBLE_EQ(lerp_keys(0.0, 2.0, 1.0, 3.0, 0.6), 0.8 + 1.8);
  EXPECT_DOUBLE_EQ(lerp_keys(0.0, 4.0, 1.0, 0.0, 0.6), 4.0 * (1.0 - 0.6) / 1.0 + 0.0 * (0.6 - 0.0) / 1.0);
}

TEST(LerpKeys, HitsBothKeysAndExtrapolatesOutside) {
  EXPECT_EQ(lerp_keys(2.0, 10.0, 4.0, 20.0, 2.0), 10.0);
  EXPECT_EQ(lerp_keys(2.0, 10.0, 4.0, 20.0, 4.0), 20.0);
  EXPECT_DOUBLE_EQ(lerp_keys(2.0, 10.0, 4.0, 20.0, 5.0), 25.0);
}

TEST(LinearPath, InterpolatesEachIntervalWithTheLecturesFormula) {
  auto path = LinearPath<2>::create({{0.0, {2, 4}}, {1.0, {3, 0}}, {3.0, {5, 2}}});
  ASSERT_TRUE(path);
  testing::expect_near<2>(path->evaluate(0.6), {2.6, 1.6}, 1e-15);
  testing::expect_near<2>(path->evaluate(2.0), {4.0, 1.0}, 1e-15);
  testing::expect_near<2>(path->derivative(2.0), {1.0, 1.0}, 1e-15);
  EXPECT_EQ(path->domain().begin, 0.0);
  EXPECT_EQ(path->domain().end, 3.0);
}

TEST(LinearPath, RejectsKeysOutOfOrder) {
  auto path = LinearPath<2>::create({{0.0, {0, 0}}, {1.0, {1, 1}}, {1.0, {2, 2}}});
  ASSERT_FALSE(path);
  EXPECT_NE(path.error().message.find("key 2"), std::string::npos) << path.error().message;
  EXPECT_FALSE(LinearPath<2>::create({{0.0, {0, 0}}}));
}

}  // namespace
}  // namespace kinema::curve
