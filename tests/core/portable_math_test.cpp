// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/portable_math.h"

#include <cmath>

#include <gtest/gtest.h>

#include "kinema/core/random.h"

namespace kinema {
namespace {

// Within one float ulp of the double-precision libm result rounded to float (so at most one ulp from
// the true value, plus libm's own error far below that).
void expect_within_an_ulp(float mine, double exact, const char* what, double x) {
  const auto rounded = static_cast<float>(exact);
  const float ulp = std::nextafter(std::abs(rounded), INFINITY) - std::abs(rounded);
  ASSERT_LE(std::abs(mine - rounded), ulp) << what << "(" << x << "): " << mine << " against " << rounded;
}

TEST(PortableMath, SinCosAtan2AcosAndExpAreWithinAnUlpOfLibm) {
  Pcg32 rng(754);
  for (int i = 0; i < 200000; ++i) {
    const auto x = static_cast<float>(rng.uniform(-60.0, 60.0));
    expect_within_an_ulp(portable::sin(x), std::sin(static_cast<double>(x)), "sin", x);
    expect_within_an_ulp(portable::cos(x), std::cos(static_cast<double>(x)), "cos", x);
    const auto y = static_cast<float>(rng.uniform(-3.0, 3.0)), z = static_cast<float>(rng.uniform(-3.0, 3.0));
    expect_within_an_ulp(portable::atan2(y, z), std::atan2(static_cast<double>(y), static_cast<double>(z)), "atan2", y);
    const auto c = static_cast<float>(rng.uniform(-1.0, 1.0));
    expect_within_an_ulp(portable::acos(c), std::acos(static_cast<double>(c)), "acos", c);
    const auto e = static_cast<float>(rng.uniform(-80.0, 80.0));
    expect_within_an_ulp(portable::exp(e), std::exp(static_cast<double>(e)), "exp", e);
  }
  // The edges: exact zeros and quadrants.
  EXPECT_EQ(portable::sin(0.0F), 0.0F);
  EXPECT_EQ(portable::cos(0.0F), 1.0F);
  EXPECT_EQ(portable::atan2(0.0F, 0.0F), 0.0F);
  EXPECT_FLOAT_EQ(portable::atan2(1.0F, 0.0F), 1.5707964F);
  EXPECT_FLOAT_EQ(portable::atan2(0.0F, -1.0F), 3.1415927F);
  EXPECT_FLOAT_EQ(portable::atan2(-1.0F, -1.0F), -2.3561945F);
  EXPECT_EQ(portable::acos(1.5F), 0.0F);
  EXPECT_FLOAT_EQ(portable::acos(-1.0F), 3.1415927F);
  EXPECT_EQ(portable::exp(0.0F), 1.0F);
  EXPECT_EQ(portable::exp(-200.0F), 0.0F);
}

TEST(PortableMath, AngleAxisAndSlerpAgreeWithGlm) {
  Pcg32 rng(3);
  for (int i = 0; i < 10000; ++i) {
    const glm::vec3 axis = glm::normalize(glm::vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
    const auto angle = static_cast<float>(rng.uniform(-7.0, 7.0));
    const glm::quat a = portable::angle_axis(angle, axis), b = glm::angleAxis(angle, axis);
    for (int c = 0; c < 4; ++c) ASSERT_NEAR(a[c], b[c], 2e-7F);
    const glm::quat q = glm::angleAxis(static_cast<float>(rng.uniform(0.0, 3.0)), axis);
    const auto t = static_cast<float>(rng.uniform(0.0, 1.0));
    const glm::quat s = portable::slerp(b, q, t);
    glm::quat g = glm::slerp(b, glm::dot(b, q) < 0.0F ? -q : q, t);
    for (int c = 0; c < 4; ++c) ASSERT_NEAR(s[c], g[c], 2e-6F);
  }
}

}  // namespace
}  // namespace kinema
