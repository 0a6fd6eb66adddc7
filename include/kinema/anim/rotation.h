// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Rotations for rotation tracks: Euler-angle input with a stated order, and the shorter-arc slerp.
#include <cstdint>
#include <optional>
#include <string_view>

#include "kinema/core/math.h"

namespace kinema::anim {

/// The order of an Euler-angle rotation, named as three.js names it: "XYZ" rotates by the matrix
/// Rx * Ry * Rz, that is about Z first, then Y, then X in the fixed frame (or X, then the new Y, then
/// the new Z about the moving frame). three.js's default is XYZ, Blender's is XYZ too.
enum class EulerOrder : std::uint8_t { XYZ, YXZ, ZXY, ZYX, YZX, XZY };

const char* to_string(EulerOrder o) noexcept;
std::optional<EulerOrder> euler_order_from_string(std::string_view name) noexcept;

/// The unit quaternion of Euler angles (radians) applied in `order`, equal to three.js's
/// Quaternion.setFromEuler(new Euler(x, y, z, order)).
Quat quat_from_euler(const Vec3& angles, EulerOrder order) noexcept;

/// The Euler angles (radians, x y z) of a unit quaternion in `order`, the inverse of
/// quat_from_euler: quat_from_euler(euler_from_quat(q, order), order) is q or -q. The middle
/// rotation's angle lies in [-pi/2, pi/2], the others in [-pi, pi]; at gimbal lock (the middle angle
/// at +-pi/2, where only the sum or difference of the others is defined) the last angle is 0.
Vec3 euler_from_quat(const Quat& q, EulerOrder order) noexcept;

/// Spherical linear interpolation along the shorter arc (q1 is negated when q0 . q1 < 0); falls back to
/// the normalised linear blend when the two are within 1e-6 rad.
Quat slerp_shortest(const Quat& q0, const Quat& q1, double u) noexcept;

}  // namespace kinema::anim
