// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Aim (look-at), as ozz-animation's IKAimJob, spread over a chain: the chain's last joint (a head, an
// eye, a gun barrel) turns so that its `forward` axis, from `offset`, points at the target and its
// `up` axis leans towards the pole; the joints before it (a spine, a neck) each take a share of the
// turn first, so that a character looks round with its whole upper body and not with its neck alone.
// Joint k turns by weights[k] of the turn still needed when its turn comes (0: none, 1: all of it);
// the last joint's weight is normally 1, which makes the aim exact. Limits and stiffness apply.
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

struct AimSettings {
  glm::vec3 forward{0.0F, 0.0F, 1.0F};  ///< In the last joint's frame: the axis that should point at the target.
  glm::vec3 up{0.0F, 1.0F, 0.0F};       ///< In the last joint's frame: the axis that leans towards the pole.
  glm::vec3 offset{0.0F};               ///< In the last joint's frame: where the aim starts (the eyes, ahead of the head joint).
  glm::vec3 pole{0.0F, 1.0F, 0.0F};     ///< Model space.
  float twist = 0.0F;                   ///< Radians about the aim, after the pole.
  std::span<const float> weights;       ///< One per chain joint; empty: 1 on the last joint, 0 on the others.
  float angular_tolerance = 1e-3F;      ///< Radians, for `reached`.
};

/// Aims the chain (one joint or more, each the parent of the next) at `target` (model space).
/// `angular_error` is the angle between the forward axis and the direction from the aim's origin to
/// the target, `error` the target's distance from the aim's line (metres), and reached is
/// angular_error <= angular_tolerance. `model` must hold the pose's current model matrices; both are
/// updated.
IkResult solve_aim(const Skeleton& skeleton, const IkChain& chain, const glm::vec3& target, const AimSettings& settings, Pose& pose,
                   std::span<glm::mat4> model) noexcept;

}  // namespace kinema::skeleton
