// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/rotation.h"

#include <array>
#include <cmath>

namespace kinema::anim {
namespace {
constexpr std::array<const char*, 6> kOrderNames = {"XYZ", "YXZ", "ZXY", "ZYX", "YZX", "XZY"};
}

const char* to_string(EulerOrder o) noexcept { return kOrderNames[static_cast<std::size_t>(o)]; }

std::optional<EulerOrder> euler_order_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kOrderNames.size(); ++i) {
    if (name == kOrderNames[i]) return static_cast<EulerOrder>(i);
  }
  return std::nullopt;
}

Quat quat_from_euler(const Vec3& angles, EulerOrder order) noexcept {
  const Quat axis[3] = {Quat(std::cos(angles.x / 2), std::sin(angles.x / 2), 0.0, 0.0),
                        Quat(std::cos(angles.y / 2), 0.0, std::sin(angles.y / 2), 0.0),
                        Quat(std::cos(angles.z / 2), 0.0, 0.0, std::sin(angles.z / 2))};
  const char* name = kOrderNames[static_cast<std::size_t>(order)];
  // "ABC" is the matrix Ra * Rb * Rc, so the quaternion qa * qb * qc.
  return axis[name[0] - 'X'] * axis[name[1] - 'X'] * axis[name[2] - 'X'];
}

Vec3 euler_from_quat(const Quat& q, EulerOrder order) noexcept {
  const char* name = kOrderNames[static_cast<std::size_t>(order)];
  const int i = name[0] - 'X', j = name[1] - 'X', k = name[2] - 'X';
  // Ri Rj Rk: an even permutation of XYZ (XYZ, YZX, ZXY) or an odd one, which flips signs.
  const double s = (j - i + 3) % 3 == 1 ? 1.0 : -1.0;
  const Mat3 m = glm::mat3_cast(glm::normalize(q));
  const auto at = [&](int row, int column) { return m[column][row]; };  // GLM is column-major
  Vec3 angles(0.0);
  const double cos_b = std::sqrt(at(i, i) * at(i, i) + at(i, j) * at(i, j));
  angles[j] = std::atan2(s * at(i, k), cos_b);
  if (cos_b > 1e-9) {
    angles[i] = std::atan2(-s * at(j, k), at(k, k));
    angles[k] = std::atan2(-s * at(i, j), at(i, i));
  } else {
    angles[i] = std::atan2(s * at(k, j), at(j, j));
    angles[k] = 0.0;
  }
  return angles;
}

Quat slerp_shortest(const Quat& q0, const Quat& q1_in, double u) noexcept {
  Quat q1 = q1_in;
  double d = glm::dot(q0, q1);
  if (d < 0.0) {
    q1 = -q1;
    d = -d;
  }
  // The angle from the chord, accurate for small angles too (acos(d) is not).
  const double half = 2.0 * std::atan2(glm::length(q1 - q0), glm::length(q1 + q0));
  if (half < 1e-6) return glm::normalize(q0 * (1.0 - u) + q1 * u);
  const double s = std::sin(half);
  return q0 * (std::sin((1.0 - u) * half) / s) + q1 * (std::sin(u * half) / s);
}

}  // namespace kinema::anim
