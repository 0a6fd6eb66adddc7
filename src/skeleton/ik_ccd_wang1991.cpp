// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_ccd_wang1991.h"

namespace kinema::skeleton {

IkResult solve_ccd_wang1991(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                            std::span<glm::mat4> model) noexcept {
  IkResult r;
  const std::span<const int> joints = chain.joints;
  const auto effector = static_cast<std::size_t>(joints.back());
  const glm::vec3 target = goal.position;
  const auto error = [&] { return glm::length(glm::vec3(model[effector][3]) - target); };
  float e = error();
  while (e > settings.tolerance && r.iterations < settings.max_iterations) {
    ++r.iterations;
    for (std::size_t k = joints.size() - 1; k-- > 0;) {
      const auto j = static_cast<std::size_t>(joints[k]);
      const glm::vec3 origin(model[j][3]);
      const glm::vec3 at(model[effector][3]);
      rotate_in_model_space(skeleton, joints[k], rotation_between(at - origin, target - origin), pose, model, chain.limit(k));
    }
    const float before = e;
    e = error();
    if (!(e < before)) break;  // no progress at all: stuck (against a limit, or out of reach and straight)
  }
  orient_effector(skeleton, chain, goal, pose, model);
  measure(chain, goal, model, settings, r);
  return r;
}

}  // namespace kinema::skeleton
