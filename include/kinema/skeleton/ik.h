// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Inverse kinematics: what every solver shares. A chain is a run of skeleton joints from a root to
// an end effector, each the parent of the next; a solver turns the chain's joints (local rotations
// of the pose) so that the effector reaches a target given in model space, and reports truthfully
// whether it reached, after how many iterations, and how far it stayed (measured on the final pose).
// Each solver lives in its own file, named after its source: ik_ccd_wang1991.h,
// ik_fabrik_aristidou2011.h, ik_two_bone.h.
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kinema/core/result.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::skeleton {

/// Stopping rules of the iterative solvers.
struct IkSettings {
  float tolerance = 1e-3F;   ///< Metres: reached when the effector is this close to the target.
  int max_iterations = 100;  ///< Sweeps over the chain at most.
};

/// What a solve did. `error` is the effector's distance from the target on the final pose, and
/// `reached` is exactly error <= tolerance.
struct IkResult {
  bool reached = false;
  int iterations = 0;  ///< Sweeps over the chain (0 when the chain was already there or was laid out straight).
  float error = 0.0F;  ///< Metres.
};

/// Checks that `chain` is a run of at least two joints of `skeleton`, each the parent of the next.
Status validate_chain(const Skeleton& skeleton, std::span<const int> chain);

/// The shortest rotation taking direction `from` to direction `to` (neither need be unit length;
/// opposite directions turn about any axis perpendicular to them).
glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to) noexcept;

/// Turns joint `joint` of the pose by the model-space rotation `turn` about its own origin, then
/// brings the model matrices of its subtree up to date. The parent's model matrix must be current.
void rotate_in_model_space(const Skeleton& skeleton, int joint, const glm::quat& turn, Pose& pose, std::span<glm::mat4> model) noexcept;

}  // namespace kinema::skeleton
