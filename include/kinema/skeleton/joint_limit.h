// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Joint limits, as every IK solver enforces them. A limit constrains a joint's local rotation
// relative to its rest rotation: local = rest * offset, and the offset (a rotation in the joint's
// own rest frame) is split by the swing-twist decomposition about the limit's axis, offset = swing *
// twist (twist about the axis, swing about an axis perpendicular to it):
//   - hinge: no swing, the twist angle within [min, max];
//   - ball: the swing within an elliptical cone (half angles swing.x about `up` and swing.y about
//     axis x up; equal for a circular cone), the twist within [twist_min, twist_max].
// Stiffness (0 free, 1 locked) is the part of each turn a solver refuses at the joint.
// Angles in radians, axes in the joint's rest frame (its bone's direction is its child's rest
// translation).
#include <cstdint>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kinema/core/result.h"

namespace kinema::skeleton {

struct JointLimit {
  enum class Kind : std::uint8_t { Free, Hinge, Ball };
  Kind kind = Kind::Free;
  glm::vec3 axis{0.0F, 1.0F, 0.0F};  ///< Hinge axis, or the ball's twist axis (usually along the bone).
  glm::vec3 up{1.0F, 0.0F, 0.0F};    ///< Ball: the first swing axis (made perpendicular to `axis`).
  float min = -3.14159265F;          ///< Hinge angle range.
  float max = 3.14159265F;
  glm::vec2 swing{3.14159265F, 3.14159265F};  ///< Ball: cone half angles about up and axis x up, in [0, pi].
  float twist_min = -3.14159265F;             ///< Ball: twist range, within [-pi, pi].
  float twist_max = 3.14159265F;
  float stiffness = 0.0F;  ///< [0, 1], any kind.
};

/// Checks a limit's numbers (finite, min <= max, angles within [-pi, pi] and swings within [0, pi],
/// axes not zero, up not along the axis, stiffness within [0, 1]); the error names the field.
Status validate(const JointLimit& limit);

/// Splits q into swing * twist about the unit `axis`. The twist's angle is in (-pi, pi].
struct SwingTwist {
  glm::quat swing;
  glm::quat twist;
  float twist_angle;
};
SwingTwist swing_twist(const glm::quat& q, const glm::vec3& axis) noexcept;

/// The rotation nearest `local` that the limit allows (by the swing and the twist separately; the
/// swing is scaled back onto the cone's edge). Free limits return `local` unchanged.
glm::quat clamp_to_limit(const JointLimit& limit, const glm::quat& rest, const glm::quat& local) noexcept;

/// An angle wrapped into (-pi, pi].
float wrap_angle(float radians) noexcept;

/// The angle between two rotations (radians; accurate near zero, where acos of a dot product is not).
float angle_between(const glm::quat& a, const glm::quat& b) noexcept;

/// How far `local` lies outside the limit, in radians (0 inside): the larger of the swing's and the
/// twist's excess. What the tests check after every solve.
float limit_excess(const JointLimit& limit, const glm::quat& rest, const glm::quat& local) noexcept;

}  // namespace kinema::skeleton
