// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/path_motion.h"

#include <cmath>

namespace kinema::anim {

Quat look_rotation(const Vec3& forward, const Vec3& up) noexcept {
  const Vec3 z = glm::normalize(forward);
  Vec3 x = glm::cross(up, z);
  double lx = glm::length(x);
  if (!(lx > 1e-12)) {
    // Up is parallel to the direction: any perpendicular will do.
    x = glm::cross(std::abs(z.y) < 0.9 ? Vec3(0.0, 1.0, 0.0) : Vec3(1.0, 0.0, 0.0), z);
    lx = glm::length(x);
  }
  x /= lx;
  const Vec3 y = glm::cross(z, x);
  return glm::normalize(glm::quat_cast(Mat3(x, y, z)));
}

}  // namespace kinema::anim
