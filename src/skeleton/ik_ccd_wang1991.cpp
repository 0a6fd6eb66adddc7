// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_ccd_wang1991.h"

namespace kinema::skeleton {

IkResult solve_ccd_wang1991(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target, const IkSettings& settings,
                            Pose& pose, std::span<glm::mat4> model) noexcept {
  IkResult r;
  const auto effector = static_cast<std::size_t>(chain.back());
  const auto error = [&] { return glm::length(glm::vec3(model[effector][3]) - target); };
  r.error = error();
  while (r.error > settings.tolerance && r.iterations < settings.max_iterations) {
    ++r.iterations;
    for (std::size_t k = chain.size() - 1; k-- > 0;) {
      const auto j = static_cast<std::size_t>(chain[k]);
      const glm::vec3 origin(model[j][3]);
      const glm::vec3 e(model[effector][3]);
      rotate_in_model_space(skeleton, chain[k], rotation_between(e - origin, target - origin), pose, model);
    }
    const float before = r.error;
    r.error = error();
    if (!(r.error < before)) break;  // no progress at all: stuck (or out of reach and straight)
  }
  r.reached = r.error <= settings.tolerance;
  return r;
}

}  // namespace kinema::skeleton
