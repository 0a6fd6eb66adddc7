// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Trigonometry and exp that give the same bits on every IEEE 754 machine: natively (glibc's libm)
// and in wasm (musl's), whose sin, atan2 and exp differ in the last bit here and there. Each is
// computed in double from +, -, *, / and sqrt alone (which IEEE rounds exactly; Kinema compiles with
// -ffp-contract=off so that no multiply-add is fused on one side only), by range reduction and a
// series whose error is far below float's precision, then rounded to float. Used where a module
// promises the same results natively and in wasm (the skeleton module's IK and joint limits); slower
// than libm's, so not for per-vertex work.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace kinema::portable {

float sin(float x) noexcept;
float cos(float x) noexcept;
float atan2(float y, float x) noexcept;
float acos(float x) noexcept;  ///< x is clamped to [-1, 1].
float exp(float x) noexcept;

/// glm::angleAxis with the portable sine and cosine: `axis` must be unit length.
glm::quat angle_axis(float angle, const glm::vec3& axis) noexcept;

/// glm::slerp (the shorter way, by angle) with portable trigonometry.
glm::quat slerp(const glm::quat& a, const glm::quat& b, float t) noexcept;

}  // namespace kinema::portable
