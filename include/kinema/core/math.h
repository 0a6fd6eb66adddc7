// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Kinema's maths types, on GLM, with the conventions of three.js and glTF 2.0: a right-handed frame
// with Y up, metres and seconds, column-major matrices, and quaternions read and written as
// (x, y, z, w). GLM stores a quaternion as (w, x, y, z) internally; use to_xyzw/from_xyzw at every
// boundary (files, JavaScript) so that the order never leaks.
#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace kinema {

using Vec2 = glm::dvec2;  ///< A 2D point or vector, metres unless stated.
using Vec3 = glm::dvec3;  ///< A 3D point or vector, metres unless stated.
using Vec4 = glm::dvec4;
using Mat3 = glm::dmat3;  ///< Column-major 3x3 matrix.
using Mat4 = glm::dmat4;  ///< Column-major 4x4 matrix.
using Quat = glm::dquat;  ///< Unit quaternion for rotations; see to_xyzw().

/// A D-dimensional vector of doubles (D = 1, 2 or 3 in Kinema's curve module).
template <int D>
using VecN = glm::vec<D, double, glm::defaultp>;

/// The world's up axis (three.js and glTF: +Y).
inline constexpr Vec3 kUp{0.0, 1.0, 0.0};

/// A quaternion as the array (x, y, z, w) used by glTF and three.js.
inline std::array<double, 4> to_xyzw(const Quat& q) { return {q.x, q.y, q.z, q.w}; }

/// The quaternion whose glTF/three.js components are (x, y, z, w).
inline Quat from_xyzw(double x, double y, double z, double w) { return Quat(w, x, y, z); }

/// Every component of v finite (no NaN, no infinity): what the readers and builders check.
template <glm::length_t D, class T, glm::qualifier Q>
bool finite(const glm::vec<D, T, Q>& v) noexcept {
  for (glm::length_t i = 0; i < D; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace kinema
