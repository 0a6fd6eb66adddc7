// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_fabrik_aristidou2011.h"

#include <array>
#include <vector>

namespace kinema::skeleton {
namespace {

glm::vec3 toward(const glm::vec3& from, const glm::vec3& to, float length) noexcept {
  const glm::vec3 d = to - from;
  const float l = glm::length(d);
  return l > 0.0F ? from + d * (length / l) : from;
}

}  // namespace

IkResult solve_fabrik_aristidou2011(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                                    const IkSettings& settings, Pose& pose, std::span<glm::mat4> model) noexcept {
  IkResult r;
  const std::size_t n = chain.size();
  // Positions and bone lengths on the stack for chains up to 32 joints (no allocation per solve).
  std::array<glm::vec3, 32> small_p;
  std::array<float, 32> small_d;
  std::vector<glm::vec3> big_p;
  std::vector<float> big_d;
  glm::vec3* p = small_p.data();
  float* d = small_d.data();
  if (n > small_p.size()) {
    big_p.resize(n);
    big_d.resize(n);
    p = big_p.data();
    d = big_d.data();
  }
  float reach = 0.0F;
  for (std::size_t i = 0; i < n; ++i) p[i] = glm::vec3(model[static_cast<std::size_t>(chain[i])][3]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    d[i] = glm::length(p[i + 1] - p[i]);
    reach += d[i];
  }
  const glm::vec3 root = p[0];
  float error = glm::length(p[n - 1] - target);
  if (error > settings.tolerance) {
    if (glm::length(target - root) >= reach) {
      // Unreachable: every joint on the line from the root towards the target.
      for (std::size_t i = 0; i + 1 < n; ++i) p[i + 1] = toward(p[i], target, d[i]);
    } else {
      while (error > settings.tolerance && r.iterations < settings.max_iterations) {
        ++r.iterations;
        // Stage 1, backward: the effector on the target, each joint back along its bone.
        p[n - 1] = target;
        for (std::size_t i = n - 1; i-- > 0;) p[i] = toward(p[i + 1], p[i], d[i]);
        // Stage 2, forward: the root back in its place, each joint out along its bone.
        p[0] = root;
        for (std::size_t i = 0; i + 1 < n; ++i) p[i + 1] = toward(p[i], p[i + 1], d[i]);
        error = glm::length(p[n - 1] - target);
      }
    }
    // Positions to rotations, from the root out: each joint turned so that its bone points at its
    // child's new position.
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const auto j = static_cast<std::size_t>(chain[i]);
      const glm::vec3 origin(model[j][3]);
      const glm::vec3 child(model[static_cast<std::size_t>(chain[i + 1])][3]);
      rotate_in_model_space(skeleton, chain[i], rotation_between(child - origin, p[i + 1] - origin), pose, model);
    }
  }
  r.error = glm::length(glm::vec3(model[static_cast<std::size_t>(chain[n - 1])][3]) - target);
  r.reached = r.error <= settings.tolerance;
  return r;
}

}  // namespace kinema::skeleton
