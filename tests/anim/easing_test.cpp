// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/easing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinema::anim {
namespace {

constexpr int kPresets = static_cast<int>(Ease::Count);

TEST(Ease, EveryPresetStartsAtZeroAndEndsAtOne) {
  for (int i = 0; i < kPresets; ++i) {
    const auto e = static_cast<Ease>(i);
    EXPECT_NEAR(ease(e, 0.0), 0.0, 1e-12) << to_string(e);
    EXPECT_NEAR(ease(e, 1.0), 1.0, 1e-12) << to_string(e);
  }
}

TEST(Ease, OutIsInMirroredAndInOutIsPointSymmetric) {
  // Penner's families: out(x) = 1 - in(1 - x); inOut(1 - x) = 1 - inOut(x).
  for (int family = static_cast<int>(Ease::SineIn); family <= static_cast<int>(Ease::BounceIn); family += 3) {
    const auto in = static_cast<Ease>(family), out = static_cast<Ease>(family + 1), in_out = static_cast<Ease>(family + 2);
    for (double x = 0.0; x <= 1.0; x += 0.03125) {
      EXPECT_NEAR(ease(out, x), 1.0 - ease(in, 1.0 - x), 1e-12) << to_string(out) << " at " << x;
      EXPECT_NEAR(ease(in_out, 1.0 - x), 1.0 - ease(in_out, x), 1e-12) << to_string(in_out) << " at " << x;
    }
  }
}

TEST(Ease, MatchesPennersPublishedShapes) {
  EXPECT_DOUBLE_EQ(ease(Ease::QuadIn, 0.5), 0.25);
  EXPECT_DOUBLE_EQ(ease(Ease::CubicInOut, 0.25), 4.0 * 0.25 * 0.25 * 0.25);
  EXPECT_DOUBLE_EQ(ease(Ease::ExpoIn, 0.5), std::pow(2.0, -5.0));
  EXPECT_NEAR(ease(Ease::SineInOut, 0.5), 0.5, 1e-15);
  // Bounce out is Penner's four parabolas: 7.5625 (x - 1.5/2.75)^2 + 0.75 on the second.
  EXPECT_DOUBLE_EQ(ease(Ease::BounceOut, 0.5), 7.5625 * std::pow(0.5 - 1.5 / 2.75, 2.0) + 0.75);
  EXPECT_DOUBLE_EQ(ease(Ease::BounceOut, 1.0 / 2.75), 1.0);
  // Penner chose s = 1.70158 for back so that it overshoots by 10%.
  double lowest = 1.0;
  for (double x = 0.0; x <= 1.0; x += 1e-5) lowest = std::min(lowest, ease(Ease::BackIn, x));
  EXPECT_NEAR(lowest, -0.1, 2e-4);
  // Elastic out overshoots: its first peak, where (10x - 0.75) 2pi/3 = pi/2, is 1 + 2^-1.5.
  EXPECT_NEAR(ease(Ease::ElasticOut, 0.15), 1.0 + std::pow(2.0, -1.5), 1e-12);  // sin = 1 at the first peak
}

TEST(CubicBezierEasing, SolvesTheTimeToTwelveDigits) {
  const CubicBezierEasing curves[] = {{0.25, 0.1, 0.25, 1.0}, {0.42, 0.0, 1.0, 1.0}, {0.0, 0.0, 0.58, 1.0},
                                      {0.0, 1.0, 0.0, 1.0},  // near-vertical start
                                      {1.0, 0.0, 1.0, 0.0},  // flat, then vertical at the end
                                      {0.5, -0.5, 0.5, 1.5}};
  for (const auto& e : curves) {
    for (double x = 0.0; x <= 1.0; x += 1.0 / 128) {
      const double u = e.solve_u(x);
      const double v = 1.0 - u;
      const double xu = 3.0 * e.x1 * u * v * v + 3.0 * e.x2 * u * u * v + u * u * u;
      EXPECT_NEAR(xu, x, 1e-12) << e.x1 << "," << e.x2 << " at " << x;
    }
  }
}

TEST(CubicBezierEasing, CssKeywordsAreTheirCubicBeziers) {
  const CubicBezierEasing ease_curve{0.25, 0.1, 0.25, 1.0};
  for (double x = 0.0; x <= 1.0; x += 0.1) EXPECT_DOUBLE_EQ(ease(Ease::CssEase, x), ease_curve(x));
  // ease-in-out is symmetric about the centre.
  for (double x = 0.0; x <= 1.0; x += 0.05) {
    EXPECT_NEAR(ease(Ease::CssEaseInOut, x) + ease(Ease::CssEaseInOut, 1.0 - x), 1.0, 1e-12);
  }
}

TEST(Steps, FollowTheCssSpecificationsPositions) {
  // CSS Easing Functions Level 1, 3.4: steps(4) at 0.24 and 0.25; jump-start starts at 1/4;
  // jump-none reaches both 0 and 1 with n - 1 jumps; jump-both has n + 1 levels.
  EXPECT_EQ(steps(0.24, 4), 0.0);
  EXPECT_EQ(steps(0.25, 4), 0.25);
  EXPECT_EQ(steps(1.0, 4), 1.0);
  EXPECT_EQ(steps(0.0, 4, StepPosition::JumpStart), 0.25);
  EXPECT_EQ(steps(0.99, 4, StepPosition::JumpStart), 1.0);
  EXPECT_EQ(steps(0.0, 5, StepPosition::JumpNone), 0.0);
  EXPECT_EQ(steps(0.5, 5, StepPosition::JumpNone), 0.5);
  EXPECT_EQ(steps(1.0, 5, StepPosition::JumpNone), 1.0);
  EXPECT_EQ(steps(0.0, 3, StepPosition::JumpBoth), 0.25);
  EXPECT_EQ(steps(1.0, 3, StepPosition::JumpBoth), 1.0);
}

TEST(Ease, NamesRoundTrip) {
  for (int i = 0; i < kPresets; ++i) {
    const auto e = static_cast<Ease>(i);
    EXPECT_EQ(ease_from_string(to_string(e)), e);
  }
  EXPECT_FALSE(ease_from_string("quadratic").has_value());
}

}  // namespace
}  // namespace kinema::anim
