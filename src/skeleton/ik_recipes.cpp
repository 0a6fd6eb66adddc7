// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_recipes.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "kinema/core/portable_math.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {

IkResult plant_feet(const Skeleton& skeleton, const FootPlanting& planting, const GroundProbe& ground, Pose& pose,
                    std::span<glm::mat4> model) {
  IkResult r;
  r.iterations = 1;
  const std::size_t n = planting.legs.size();
  std::vector<glm::vec3> wanted(n);
  std::vector<std::optional<GroundHit>> hits(n);
  std::vector<glm::quat> foot(n);  // each ankle's animated model rotation, which it keeps (tilted to the slope)
  // 1. Where each ankle should be: its animated height above the ground under it.
  float drop = 0.0F;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 ankle(model[static_cast<std::size_t>(planting.legs[i][2])][3]);
    hits[i] = ground(ankle.x, ankle.z);
    wanted[i] = ankle;
    foot[i] = model_rotation(model, planting.legs[i][2]);
    if (hits[i]) {
      wanted[i].y = ankle.y + hits[i]->height;
      drop = std::min(drop, hits[i]->height);  // the lowest ground below y = 0
    }
  }
  // 2. The pelvis down by the lowest foot's drop (in its parent's frame), so that each leg can reach.
  if (drop < 0.0F) {
    const auto p = static_cast<std::size_t>(planting.pelvis);
    const int parent = skeleton.parents()[p];
    const glm::mat4 to_parent = parent < 0 ? glm::mat4(1.0F) : glm::inverse(model[static_cast<std::size_t>(parent)]);
    pose.translation[p] += glm::vec3(to_parent * glm::vec4(0.0F, drop, 0.0F, 0.0F));
    local_to_model(skeleton, pose, planting.pelvis, model);
  }
  // 3. Each leg by two-bone IK, then the ankle turned onto the slope.
  TwoBoneSettings legs;
  legs.pole = planting.knee_pole;
  // No softening: a foot short of the ground would float (the pelvis drop keeps the legs bent).
  legs.tolerance = 1e-4F;
  r.reached = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (!hits[i]) continue;
    const IkResult leg = solve_two_bone(skeleton, IkChain(planting.legs[i]), wanted[i], legs, pose, model);
    r.error = std::max(r.error, leg.error);
    r.reached = r.reached && leg.reached;
    const glm::vec3 normal = glm::normalize(hits[i]->normal);
    glm::quat slope = rotation_between(glm::vec3(0.0F, 1.0F, 0.0F), normal);
    const float angle = angle_between(glm::quat(1.0F, 0.0F, 0.0F, 0.0F), slope);
    if (angle > planting.max_slope) slope = portable::slerp(glm::quat(1.0F, 0.0F, 0.0F, 0.0F), slope, planting.max_slope / angle);
    const int a = planting.legs[i][2];
    rotate_in_model_space(skeleton, a, glm::normalize(slope * foot[i] * glm::inverse(model_rotation(model, a))), pose, model);
  }
  return r;
}

}  // namespace kinema::skeleton
