// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/joint_limit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinema/core/math.h"
#include "kinema/core/portable_math.h"

namespace kinema::skeleton {
namespace {

constexpr float kPi = 3.14159265358979F;
constexpr float kAngleSlack = 1e-5F;  // float pi and the caller's pi may differ in the last bits

// The angle in [lo, hi] nearest a around the circle.
float clamp_angle(float a, float lo, float hi) noexcept {
  if (a >= lo && a <= hi) return a;
  return std::abs(wrap_angle(a - lo)) <= std::abs(wrap_angle(a - hi)) ? lo : hi;
}

glm::quat clamp_offset(const JointLimit& limit, const glm::quat& offset) noexcept {
  const glm::vec3 axis = glm::normalize(limit.axis);
  const SwingTwist st = swing_twist(offset, axis);
  if (limit.kind == JointLimit::Kind::Hinge) return portable::angle_axis(clamp_angle(st.twist_angle, limit.min, limit.max), axis);
  // Ball: the swing as a rotation vector (perpendicular to the axis) in the (up, side) basis.
  const glm::vec3 up = glm::normalize(limit.up - glm::dot(limit.up, axis) * axis);
  const glm::vec3 side = glm::cross(axis, up);
  const glm::quat sw = st.swing.w < 0.0F ? -st.swing : st.swing;  // the short way round
  const glm::vec3 v(sw.x, sw.y, sw.z);
  const float s = glm::length(v);
  glm::quat swing = sw;
  if (s > 0.0F) {
    const float angle = 2.0F * portable::atan2(s, sw.w);
    float a = angle * glm::dot(v, up) / s, b = angle * glm::dot(v, side) / s;
    if (limit.swing.x <= 0.0F) a = 0.0F;
    if (limit.swing.y <= 0.0F) b = 0.0F;
    const float ea = limit.swing.x > 0.0F ? a / limit.swing.x : 0.0F, eb = limit.swing.y > 0.0F ? b / limit.swing.y : 0.0F;
    const float r = std::sqrt(ea * ea + eb * eb);
    if (r > 1.0F) {
      a /= r;
      b /= r;
    }
    const glm::vec3 w = a * up + b * side;
    const float wl = glm::length(w);
    swing = wl > 0.0F ? portable::angle_axis(wl, w / wl) : glm::quat(1.0F, 0.0F, 0.0F, 0.0F);
  }
  const glm::quat twist = portable::angle_axis(clamp_angle(st.twist_angle, limit.twist_min, limit.twist_max), axis);
  return swing * twist;
}

}  // namespace

Status validate(const JointLimit& limit) {
  const auto angle = [](float a) { return std::isfinite(a) && a >= -kPi - kAngleSlack && a <= kPi + kAngleSlack; };
  if (!(limit.stiffness >= 0.0F && limit.stiffness <= 1.0F)) return fail("stiffness: expected a number from 0 to 1");
  if (limit.kind == JointLimit::Kind::Free) return {};
  if (!finite(limit.axis) || glm::length(limit.axis) < 1e-6F) return fail("axis: expected a finite, non-zero direction");
  if (limit.kind == JointLimit::Kind::Hinge) {
    if (!angle(limit.min)) return fail("min: expected an angle from -pi to pi (radians)");
    if (!angle(limit.max)) return fail("max: expected an angle from -pi to pi (radians)");
    if (limit.min > limit.max) return fail("min: " + std::to_string(limit.min) + " is above max " + std::to_string(limit.max));
    return {};
  }
  if (!finite(limit.up) || glm::length(glm::cross(glm::normalize(limit.axis), limit.up)) < 1e-6F) {
    return fail("up: expected a finite direction not along the axis");
  }
  for (int i = 0; i < 2; ++i) {
    if (!(std::isfinite(limit.swing[i]) && limit.swing[i] >= 0.0F && limit.swing[i] <= kPi + kAngleSlack)) {
      return fail("swing[" + std::to_string(i) + "]: expected a half angle from 0 to pi (radians)");
    }
  }
  if (!angle(limit.twist_min)) return fail("twist_min: expected an angle from -pi to pi (radians)");
  if (!angle(limit.twist_max)) return fail("twist_max: expected an angle from -pi to pi (radians)");
  if (limit.twist_min > limit.twist_max) {
    return fail("twist_min: " + std::to_string(limit.twist_min) + " is above twist_max " + std::to_string(limit.twist_max));
  }
  return {};
}

float wrap_angle(float a) noexcept {
  a = std::remainder(a, 2.0F * kPi);
  return a <= -kPi ? a + 2.0F * kPi : a;
}

float angle_between(const glm::quat& a, const glm::quat& b) noexcept {
  const glm::quat d = glm::conjugate(a) * b;
  return 2.0F * portable::atan2(glm::length(glm::vec3(d.x, d.y, d.z)), std::abs(d.w));
}

SwingTwist swing_twist(const glm::quat& q, const glm::vec3& axis) noexcept {
  const float along = q.x * axis.x + q.y * axis.y + q.z * axis.z;
  glm::quat twist(q.w, along * axis.x, along * axis.y, along * axis.z);
  const float n = std::sqrt(twist.w * twist.w + along * along);
  // A swing of exactly half a turn leaves no twist to find: call it none.
  twist = n > 1e-9F ? glm::quat(twist.w / n, twist.x / n, twist.y / n, twist.z / n) : glm::quat(1.0F, 0.0F, 0.0F, 0.0F);
  const float angle = wrap_angle(2.0F * portable::atan2(n > 1e-9F ? along / n : 0.0F, n > 1e-9F ? q.w / n : 1.0F));
  return {q * glm::conjugate(twist), twist, angle};
}

glm::quat clamp_to_limit(const JointLimit& limit, const glm::quat& rest, const glm::quat& local) noexcept {
  if (limit.kind == JointLimit::Kind::Free) return local;
  return glm::normalize(rest * clamp_offset(limit, glm::conjugate(rest) * local));
}

float limit_excess(const JointLimit& limit, const glm::quat& rest, const glm::quat& local) noexcept {
  if (limit.kind == JointLimit::Kind::Free) return 0.0F;
  const glm::quat offset = glm::conjugate(rest) * glm::normalize(local);
  return angle_between(offset, clamp_offset(limit, offset));
}

}  // namespace kinema::skeleton
