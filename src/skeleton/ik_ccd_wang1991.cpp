// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_ccd_wang1991.h"

#include "ik_chain_state.h"

namespace kinema::skeleton {

IkResult solve_ccd_wang1991(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                            std::span<glm::mat4> model) noexcept {
  IkResult r;
  const glm::vec3 target = goal.position;
  int stalled = 0;
  for (;;) {
    detail::ChainState c(skeleton, chain, pose, model);
    const std::size_t n = c.size();
    float e = glm::length(c.effector() - target);
    while (e > settings.tolerance && r.iterations < settings.max_iterations && stalled < 3) {
      ++r.iterations;
      // From the joint next to the effector back to the root; each turn carries the effector along,
      // and the chain is brought up to date once per sweep.
      glm::vec3 effector = c.effector();
      for (std::size_t k = n - 1; k-- > 0;) c.aim_carrying(k, target, effector);
      c.follow(0);
      const float before = e;
      e = glm::length(c.effector() - target);
      // No progress for three sweeps: stuck (against a limit, or out of reach and straight). One
      // sweep can fail to improve by float rounding alone near convergence.
      stalled = e < before ? 0 : stalled + 1;
    }
    c.store(pose, model);
    measure(chain, IkGoal(target), model, settings, r);
    // The chain's own arithmetic rounds differently from the model matrices': where it said within
    // the tolerance and they say a hair outside, sweep on from what they say.
    if (r.reached || e > settings.tolerance || r.iterations >= settings.max_iterations) break;
  }
  orient_effector(skeleton, chain, goal, pose, model);
  measure(chain, goal, model, settings, r);
  return r;
}

}  // namespace kinema::skeleton
