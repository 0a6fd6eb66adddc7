// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "curve/test_curves.h"
#include "kinema/curve/bezier.h"

namespace kinema::curve {
namespace {

// The helix (r cos t, c t, r sin t): curvature r / (r^2 + c^2), torsion c / (r^2 + c^2).
struct Helix {
  double r = 1.0, c = 0.5;
  Domain domain() const { return {0.0, 4.0 * std::numbers::pi}; }
  Vec3 evaluate(double t) const { return {r * std::cos(t), c * t, r * std::sin(t)}; }
  Vec3 derivative(double t) const { return {-r * std::sin(t), c, r * std::cos(t)}; }
  Vec3 second_derivative(double t) const { return {-r * std::cos(t), 0.0, -r * std::sin(t)}; }
};

TEST(Curvature, OfAHelixIsROverRSquaredPlusCSquared) {
  const Helix h;
  for (double t = 0.0; t < 6.0; t += 0.5)
    EXPECT_NEAR(curvature<3>(h.derivative(t), h.second_derivative(t)), 1.0 / 1.25, 1e-14);
}

TEST(FrenetFrame, IsOrthonormalAndPointsTowardTheAxisOfAHelix) {
  const Helix h;
  for (double t = 0.0; t < 6.0; t += 0.7) {
    const Frame f = frenet_frame(h, t);
    EXPECT_NEAR(glm::dot(f.tangent, f.normal), 0.0, 1e-14);
    EXPECT_NEAR(glm::length(f.normal), 1.0, 1e-14);
    EXPECT_NEAR(glm::length(f.binormal), 1.0, 1e-14);
    testing::expect_near<3>(f.normal, {-std::cos(t), 0.0, -std::sin(t)}, 1e-14);
  }
}

// The rotation-minimising frame turns against the Frenet frame at the rate of the torsion:
// after arc length s the angle between their normals is tau s (Bishop 1975).
TEST(RotationMinimizingFrames, TwistAgainstFrenetByTheTorsion) {
  const Helix h;
  std::vector<double> t;
  const int n = 4000;
  for (int i = 0; i <= n; ++i) t.push_back(2.0 * i / n);
  const auto frames = rotation_minimizing_frames(h, t, frenet_frame(h, 0.0).normal);
  const double tau = 0.5 / 1.25, speed = std::sqrt(1.25);
  for (int i = 0; i <= n; i += 500) {
    const Frame& f = frames[static_cast<std::size_t>(i)];
    EXPECT_NEAR(glm::dot(f.normal, f.tangent), 0.0, 1e-12);
    const Frame fr = frenet_frame(h, t[static_cast<std::size_t>(i)]);
    const double angle = std::atan2(glm::dot(glm::cross(fr.normal, f.normal), f.tangent), glm::dot(fr.normal, f.normal));
    EXPECT_NEAR(std::abs(angle), tau * speed * t[static_cast<std::size_t>(i)], 1e-5);
  }
}

TEST(RotationMinimizingFrames, KeepTheNormalOfAPlanarCurve) {
  const auto c = BezierCurve<3>::create({{0, 0, 0}, {1, 2, 0}, {2, -2, 0}, {3, 0, 0}});  // an S in z = 0
  std::vector<double> u;
  for (int i = 0; i <= 100; ++i) u.push_back(i / 100.0);
  const auto frames = rotation_minimizing_frames(*c, u, Vec3(0, 0, 1));
  for (const auto& f : frames) testing::expect_near<3>(f.normal, {0, 0, 1}, 1e-12);
  // The Frenet normal flips at the inflection; the rotation-minimising one does not.
  EXPECT_LT(glm::dot(frenet_frame(*c, 0.1).binormal, frenet_frame(*c, 0.9).binormal), 0.0);
}

}  // namespace
}  // namespace kinema::curve
