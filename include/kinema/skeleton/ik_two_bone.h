// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Analytic two-bone IK (a leg: hip, knee, ankle; an arm: shoulder, elbow, wrist), as
// ozz-animation's IKTwoBoneJob: the law of cosines sets the middle joint's bend, the start joint
// points the end at the target, and the whole limb turns about the start-target axis so that the
// middle joint lies in the plane of the pole vector, plus a twist. Near full reach the target can be
// softened (Andy Nicholas's "soft IK"): the reach approaches full extension smoothly instead of
// snapping straight.
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

struct TwoBoneSettings {
  glm::vec3 pole{0.0F, 0.0F, 1.0F};  ///< Model space: the side the middle joint bends towards.
  float twist = 0.0F;                ///< Radians about the start-target axis, after the pole.
  float soften = 1.0F;               ///< 1: no softening; s < 1: softening starts at s x full reach.
  float tolerance = 1e-6F;           ///< Metres, for `reached`.
  float angular_tolerance = 1e-3F;   ///< Radians, for goals with an orientation.
};

/// Turns the chain's three joints start, mid and end (validate_chain()) so that end reaches the goal
/// (model space); then each limit's stiffness keeps that part of the joint's old rotation, the limits
/// clamp, and an orientation goal is given to the end joint. `model` must hold the pose's current
/// model matrices; both are updated. `iterations` is always 1.
IkResult solve_two_bone(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const TwoBoneSettings& settings, Pose& pose,
                        std::span<glm::mat4> model) noexcept;

/// The distance soft IK aims for when the target is `distance` from the start of a limb that
/// reaches `reach`: the distance itself up to soften x reach, then rising smoothly (continuous, with
/// a continuous slope) towards the reach, which it approaches without ever getting there.
float soft_reach(float distance, float reach, float soften) noexcept;

}  // namespace kinema::skeleton
