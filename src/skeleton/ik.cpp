// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik.h"

#include <cmath>

#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {

Status validate_chain(const Skeleton& skeleton, std::span<const int> chain) {
  if (chain.size() < 2) return fail("chain: expected at least two joints, found " + std::to_string(chain.size()));
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (chain[i] < 0 || static_cast<std::size_t>(chain[i]) >= skeleton.joint_count()) {
      return fail("chain[" + std::to_string(i) + "]: joint " + std::to_string(chain[i]) + " is out of range (the skeleton has " +
                  std::to_string(skeleton.joint_count()) + ")");
    }
    if (i > 0 && skeleton.parents()[static_cast<std::size_t>(chain[i])] != chain[i - 1]) {
      return fail("chain[" + std::to_string(i) + "]: joint " + std::to_string(chain[i]) + "'s parent is not chain[" + std::to_string(i - 1) +
                  "] (joint " + std::to_string(chain[i - 1]) + ")");
    }
  }
  return {};
}

glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to) noexcept {
  const float lf = glm::length(from), lt = glm::length(to);
  if (!(lf > 0.0F) || !(lt > 0.0F)) return glm::quat(1.0F, 0.0F, 0.0F, 0.0F);
  const glm::vec3 a = from / lf, b = to / lt;
  const float d = glm::dot(a, b);
  if (d < -0.999999F) {
    // Opposite: half a turn about any perpendicular axis.
    glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), a);
    if (glm::dot(axis, axis) < 1e-6F) axis = glm::cross(glm::vec3(0, 1, 0), a);
    return glm::angleAxis(3.14159265358979F, glm::normalize(axis));
  }
  // The half-way quaternion: (1 + d, a x b) normalised, no trigonometry.
  const glm::vec3 c = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0F + d, c.x, c.y, c.z));
}

void rotate_in_model_space(const Skeleton& skeleton, int joint, const glm::quat& turn, Pose& pose, std::span<glm::mat4> model) noexcept {
  const auto j = static_cast<std::size_t>(joint);
  const int p = skeleton.parents()[j];
  // The parent's model rotation (its matrix without scale): the turn seen from the parent's frame.
  const glm::quat parent = p < 0 ? glm::quat(1.0F, 0.0F, 0.0F, 0.0F) : decompose(model[static_cast<std::size_t>(p)]).rotation;
  pose.rotation[j] = glm::normalize(glm::inverse(parent) * turn * parent * pose.rotation[j]);
  local_to_model(skeleton, pose, joint, model);
}

}  // namespace kinema::skeleton
