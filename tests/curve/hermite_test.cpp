// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/hermite.h"

#include <gtest/gtest.h>

#include "curve/test_curves.h"

namespace kinema::curve {
namespace {

using testing::expect_near;

TEST(HermiteSegment, InterpolatesEndPointsAndTangents) {
  const HermiteSegment<2> h{{1, 2}, {3, -1}, {4, 0}, {0, 5}};
  EXPECT_EQ(h.evaluate(0.0), Vec2(1, 2));
  EXPECT_EQ(h.evaluate(1.0), Vec2(4, 0));
  expect_near<2>(h.derivative(0.0), {3, -1}, 1e-15);
  expect_near<2>(h.derivative(1.0), {0, 5}, 1e-15);
  for (double u = 0.1; u < 1.0; u += 0.2) {
    expect_near<2>(h.derivative(u), testing::central_difference([&](double x) { return h.evaluate(x); }, u), 1e-7);
    expect_near<2>(h.second_derivative(u),
                   testing::central_difference([&](double x) { return h.derivative(x); }, u), 1e-6);
  }
}

TEST(HermiteBasis, PointWeightsSumToOneAndTangentWeightsVanishAtTheEnds) {
  for (double u = 0.0; u <= 1.0; u += 0.125) {
    const auto h = hermite_basis(u);
    EXPECT_NEAR(h[0] + h[2], 1.0, 1e-15);
  }
  EXPECT_EQ(hermite_basis(0.0)[1], 0.0);
  EXPECT_EQ(hermite_basis(1.0)[3], 0.0);
  EXPECT_EQ(hermite_basis(0.5)[0], 0.5);
}

}  // namespace
}  // namespace kinema::curve
