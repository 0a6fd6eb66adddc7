// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include <gtest/gtest.h>

#include "kinema/anim/color.h"
#include "kinema/anim/rotation.h"

namespace kinema::anim {
namespace {

TEST(Color, SrgbTransferMatchesTheStandard) {
  // IEC 61966-2-1: the linear segment below 0.04045, the 2.4 power above.
  EXPECT_NEAR(srgb_to_linear(0.5), 0.21404114048223255, 1e-15);
  EXPECT_NEAR(srgb_to_linear(0.04045), 0.04045 / 12.92, 1e-15);
  for (double c = 0.0; c <= 1.0; c += 0.01) EXPECT_NEAR(linear_to_srgb(srgb_to_linear(c)), c, 1e-12);
}

TEST(Color, OklabMatchesOttossonsTable) {
  // Ottosson's post lists: white (1, 0, 0); linear red (1, 0, 0) -> (0.6279554, 0.2248631, 0.1258463).
  const Vec3 white = linear_srgb_to_oklab(Vec3(1.0));
  EXPECT_NEAR(white.x, 1.0, 1e-4);
  EXPECT_NEAR(white.y, 0.0, 1e-4);
  const Vec3 red = linear_srgb_to_oklab(Vec3(1, 0, 0));
  EXPECT_NEAR(red.x, 0.6279554, 1e-6);
  EXPECT_NEAR(red.y, 0.2248631, 1e-6);
  EXPECT_NEAR(red.z, 0.1258463, 1e-6);
  const Vec3 back = oklab_to_linear_srgb(red);
  EXPECT_NEAR(back.x, 1.0, 1e-6);
  EXPECT_NEAR(back.y, 0.0, 1e-6);
}

TEST(Color, ReadsCssHexColours) {
  const auto c = color_from_hex("#ff800080");
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->r, 1.0);
  EXPECT_NEAR(c->g, srgb_to_linear(128.0 / 255.0), 1e-15);
  EXPECT_NEAR(c->a, 128.0 / 255.0, 1e-15);
  EXPECT_TRUE(color_from_hex("#fff"));
  EXPECT_FALSE(color_from_hex("fff"));
  EXPECT_FALSE(color_from_hex("#ggg"));
}

TEST(EulerOrder, ComposesTheAxisRotationsInTheStatedOrder) {
  const Vec3 angles(0.3, -1.1, 2.0);
  const Mat3 rx = Mat3(glm::mat3_cast(glm::angleAxis(angles.x, Vec3(1, 0, 0))));
  const Mat3 ry = Mat3(glm::mat3_cast(glm::angleAxis(angles.y, Vec3(0, 1, 0))));
  const Mat3 rz = Mat3(glm::mat3_cast(glm::angleAxis(angles.z, Vec3(0, 0, 1))));
  const struct { EulerOrder order; Mat3 m; } cases[] = {{EulerOrder::XYZ, rx * ry * rz}, {EulerOrder::YXZ, ry * rx * rz},
                                                        {EulerOrder::ZXY, rz * rx * ry}, {EulerOrder::ZYX, rz * ry * rx},
                                                        {EulerOrder::YZX, ry * rz * rx}, {EulerOrder::XZY, rx * rz * ry}};
  for (const auto& c : cases) {
    const Mat3 got = glm::mat3_cast(quat_from_euler(angles, c.order));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[i][j], c.m[i][j], 1e-12) << to_string(c.order);
    EXPECT_EQ(euler_order_from_string(to_string(c.order)), c.order);
  }
}

// euler_from_quat undoes quat_from_euler in every order: for random angles (middle within
// +-pi/2) the same angles come back, and at and near gimbal lock the same rotation does.
TEST(EulerOrder, EulerFromQuatInvertsQuatFromEuler) {
  unsigned state = 12345;
  const auto next = [&] {
    state = state * 1664525U + 1013904223U;
    return static_cast<double>(state >> 8) / static_cast<double>(1U << 24);
  };
  for (const EulerOrder order : {EulerOrder::XYZ, EulerOrder::YXZ, EulerOrder::ZXY, EulerOrder::ZYX, EulerOrder::YZX, EulerOrder::XZY}) {
    const char* name = to_string(order);
    const int middle = name[1] - 'X';
    for (int k = 0; k < 2000; ++k) {
      Vec3 a(-3.1 + 6.2 * next(), -3.1 + 6.2 * next(), -3.1 + 6.2 * next());
      a[middle] = -1.5 + 3.0 * next();
      if (k % 10 == 0) a[middle] = (k % 20 == 0 ? 1.0 : -1.0) * (1.5707963267948966 - (k % 30 == 0 ? 0.0 : 1e-7 * next()));
      const Quat q = quat_from_euler(a, order);
      const Vec3 back = euler_from_quat(q, order);
      const Quat again = quat_from_euler(back, order);
      ASSERT_NEAR(std::abs(glm::dot(q, again)), 1.0, 1e-12) << name << " " << a.x << " " << a.y << " " << a.z;
      if (std::abs(a[middle]) < 1.5) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], a[c], 1e-9) << name;
      }
    }
  }
}

TEST(Slerp, TakesTheShorterArcAndKeepsUnitLength) {
  const Quat a = glm::angleAxis(0.2, glm::normalize(Vec3(1, 2, 3)));
  const Quat b = glm::angleAxis(2.9, glm::normalize(Vec3(-1, 0, 1)));
  for (double u = 0.0; u <= 1.0; u += 0.1) {
    const Quat s = slerp_shortest(a, -b, u);
    EXPECT_NEAR(glm::length(s), 1.0, 1e-12);
    const Quat g = glm::slerp(a, b, u);  // GLM's slerp also takes the shorter arc
    EXPECT_NEAR(std::abs(glm::dot(s, g)), 1.0, 1e-12);
  }
  // Nearly equal rotations (the nlerp branch).
  const Quat c = glm::angleAxis(1e-8, Vec3(0, 1, 0));
  EXPECT_NEAR(glm::length(slerp_shortest(Quat(1, 0, 0, 0), c, 0.5)), 1.0, 1e-12);
}

}  // namespace
}  // namespace kinema::anim
