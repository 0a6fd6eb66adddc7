// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/path_motion.h"

#include <gtest/gtest.h>

#include "kinema/curve/catmull_rom.h"
#include "kinema/curve/spline.h"

namespace kinema::anim {
namespace {

curve::CatmullRomSpline<3> helix_like() {
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(std::cos(i * 0.9) * 3.0, i * 0.5, std::sin(i * 0.9) * 3.0);
  return curve::CatmullRomSpline<3>::create(points, 0.5).value();
}

TEST(PathMotion, TravelsEqualLengthsInEqualTimes) {
  const PathMotion motion(helix_like());
  const curve::ArcLengthTable<curve::CatmullRomSpline<3>> table(helix_like());
  for (int i = 0; i <= 20; ++i) {
    const PathPose pose = motion.at(i / 20.0);
    EXPECT_NEAR(table.length_at(pose.parameter), motion.length() * i / 20.0, 1e-7 * motion.length());
  }
  EXPECT_NEAR(glm::length(motion.at(0.0).position - helix_like().points().front()), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(motion.at(1.0).position - helix_like().points().back()), 0.0, 1e-9);
}

TEST(PathMotion, EasesItsProgress) {
  const PathMotion motion(helix_like(), Ease::QuadIn);
  const curve::ArcLengthTable<curve::CatmullRomSpline<3>> table(helix_like());
  EXPECT_NEAR(table.length_at(motion.at(0.5).parameter), 0.25 * motion.length(), 1e-7 * motion.length());
  EXPECT_NEAR(table.length_at(motion.at_time(3.0, 4.0).parameter), 0.5625 * motion.length(), 1e-7 * motion.length());
}

TEST(PathMotion, FacesAlongTheTangentWithTheUpVector) {
  const PathMotion motion(helix_like(), Ease::Linear, PathOrientation::Tangent);
  for (int i = 0; i <= 10; ++i) {
    const PathPose pose = motion.at(i / 10.0);
    const Vec3 tangent = glm::normalize(motion.curve().derivative(pose.parameter));
    const Vec3 forward = pose.rotation * Vec3(0, 0, 1);
    const Vec3 up = pose.rotation * Vec3(0, 1, 0);
    EXPECT_NEAR(glm::length(forward - tangent), 0.0, 1e-9);
    EXPECT_NEAR(glm::dot(up, tangent), 0.0, 1e-9);
    EXPECT_GT(up.y, 0.0);  // as close to +Y as the tangent allows
    EXPECT_NEAR(glm::dot(glm::cross(up, Vec3(0, 1, 0)), tangent), 0.0, 1e-9);  // up lies in the plane of Y and the tangent
  }
}

TEST(PathMotion, RotationMinimisingFramesDoNotTwist) {
  // A vertical loop: the tangent passes straight up, where an up-vector frame flips; the
  // rotation-minimising normal stays continuous.
  std::vector<Vec3> points = {{0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {3, 3, 0}, {2, 4, 0}, {0, 4, 0}};
  const auto path = curve::CatmullRomSpline<3>::create(points, 0.5).value();
  const PathMotion motion(path, Ease::Linear, PathOrientation::RotationMinimizing, Vec3(0, 0, 1));
  Vec3 previous = motion.at(0.0).rotation * Vec3(0, 1, 0);
  for (int i = 1; i <= 200; ++i) {
    const PathPose pose = motion.at(i / 200.0);
    const Vec3 tangent = glm::normalize(path.derivative(pose.parameter));
    EXPECT_NEAR(glm::length(pose.rotation * Vec3(0, 0, 1) - tangent), 0.0, 1e-9);
    const Vec3 normal = pose.rotation * Vec3(0, 1, 0);
    EXPECT_GT(glm::dot(normal, previous), 0.99) << i;  // no jump between neighbouring samples
    // A planar curve's rotation-minimising normal stays perpendicular to the plane.
    EXPECT_NEAR(std::abs(normal.z), 1.0, 1e-6);
    previous = normal;
  }
}

}  // namespace
}  // namespace kinema::anim
