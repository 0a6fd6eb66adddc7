// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// IK recipes on a character, each a few solver calls in the order animators use them:
//   - plant_feet: feet on uneven ground. A ray down from each ankle finds the ground; the ankle keeps
//     its animated height above it (the clip was made on flat ground at y = 0); the pelvis is lowered
//     as far as the lowest foot needs, so that every leg can reach; two-bone IK sets each leg, and
//     each ankle turns so that the foot lies on the ground's slope.
// The other two recipes are one solver call each (docs/skeleton.md shows them): a head looking at a
// point is solve_aim on the spine-to-head chain with weights rising to 1; a hand reaching is
// solve_two_bone on shoulder, elbow and wrist with the elbow's pole down and back.
// Model space is y up.
#include <array>
#include <functional>
#include <optional>
#include <span>

#include "kinema/skeleton/ik_two_bone.h"

namespace kinema::skeleton {

/// What a ray straight down found: the ground's height and its normal there.
struct GroundHit {
  float height = 0.0F;
  glm::vec3 normal{0.0F, 1.0F, 0.0F};
};

/// The ground under a point (x, z) of model space; nullopt where there is none (the foot keeps its pose).
using GroundProbe = std::function<std::optional<GroundHit>(float x, float z)>;

struct FootPlanting {
  int pelvis = 0;                            ///< The joint lowered (it must be an ancestor of every leg).
  std::span<const std::array<int, 3>> legs;  ///< Hip, knee and ankle of each leg.
  glm::vec3 knee_pole{0.0F, 0.0F, 1.0F};     ///< Model space: the side knees bend towards (forward).
  float max_slope = 0.8F;                    ///< Radians: the ankle follows the slope up to this much.
};

/// Plants the feet of the current pose on the ground. `error` is the largest distance of an ankle
/// from where it should be (reached: within 1e-4 m). `model` must hold the pose's current model
/// matrices; both are updated.
IkResult plant_feet(const Skeleton& skeleton, const FootPlanting& planting, const GroundProbe& ground, Pose& pose,
                    std::span<glm::mat4> model);

}  // namespace kinema::skeleton
