// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_fabrik_aristidou2011.h"

#include <algorithm>
#include <array>
#include <vector>

namespace kinema::skeleton {
namespace {

glm::vec3 toward(const glm::vec3& from, const glm::vec3& to, float length) noexcept {
  const glm::vec3 d = to - from;
  const float l = glm::length(d);
  return l > 0.0F ? from + d * (length / l) : from;
}

// One iteration of Algorithm 1: backward from the target, forward from the root.
void reach_once(glm::vec3* p, const float* d, std::size_t n, const glm::vec3& root, const glm::vec3& target) noexcept {
  p[n - 1] = target;
  for (std::size_t i = n - 1; i-- > 0;) p[i] = toward(p[i + 1], p[i], d[i]);
  p[0] = root;
  for (std::size_t i = 0; i + 1 < n; ++i) p[i + 1] = toward(p[i], p[i + 1], d[i]);
}

// Positions to rotations, from the root out: each joint turned so that its bone points at its
// child's new position (less its stiffness, within its limit), then the positions the pose really has.
void to_rotations(const Skeleton& skeleton, const IkChain& chain, glm::vec3* p, Pose& pose, std::span<glm::mat4> model) noexcept {
  const std::size_t n = chain.joints.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const auto j = static_cast<std::size_t>(chain.joints[i]);
    const glm::vec3 origin(model[j][3]);
    const glm::vec3 child(model[static_cast<std::size_t>(chain.joints[i + 1])][3]);
    rotate_in_model_space(skeleton, chain.joints[i], rotation_between(child - origin, p[i + 1] - origin), pose, model, chain.limit(i));
  }
  for (std::size_t i = 0; i < n; ++i) p[i] = glm::vec3(model[static_cast<std::size_t>(chain.joints[i])][3]);
}

bool constrained(const IkChain& chain) noexcept {
  return std::any_of(chain.limits.begin(), chain.limits.end(),
                     [](const JointLimit& l) { return l.kind != JointLimit::Kind::Free || l.stiffness > 0.0F; });
}

}  // namespace

IkResult solve_fabrik_aristidou2011(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                                    std::span<glm::mat4> model) noexcept {
  IkResult r;
  const std::size_t n = chain.joints.size();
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
  for (std::size_t i = 0; i < n; ++i) p[i] = glm::vec3(model[static_cast<std::size_t>(chain.joints[i])][3]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    d[i] = glm::length(p[i + 1] - p[i]);
    reach += d[i];
  }
  const glm::vec3 root = p[0], target = goal.position;
  float error = glm::length(p[n - 1] - target);
  if (error > settings.tolerance) {
    if (constrained(chain)) {
      // With limits the positions are turned into (limited) rotations after every iteration, and
      // the next iteration starts from the positions the limited pose really has.
      int stalled = 0;
      while (error > settings.tolerance && r.iterations < settings.max_iterations && stalled < 3) {
        ++r.iterations;
        reach_once(p, d, n, root, target);
        to_rotations(skeleton, chain, p, pose, model);
        const float e = glm::length(p[n - 1] - target);
        stalled = e < error ? 0 : stalled + 1;
        error = e;
      }
    } else {
      if (glm::length(target - root) >= reach) {
        // Unreachable: every joint on the line from the root towards the target.
        for (std::size_t i = 0; i + 1 < n; ++i) p[i + 1] = toward(p[i], target, d[i]);
      } else {
        while (error > settings.tolerance && r.iterations < settings.max_iterations) {
          ++r.iterations;
          reach_once(p, d, n, root, target);
          error = glm::length(p[n - 1] - target);
        }
      }
      to_rotations(skeleton, chain, p, pose, model);
    }
  }
  orient_effector(skeleton, chain, goal, pose, model);
  measure(chain, goal, model, settings, r);
  return r;
}

}  // namespace kinema::skeleton
