// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Cyclic coordinate descent: L.-C. T. Wang and C. C. Chen, "A combined optimization method for
// solving the inverse kinematics problem of mechanical manipulators", IEEE Transactions on Robotics
// and Automation 7(4), 1991. Each sweep turns every joint from the one next to the effector back to
// the root so that the effector points at the target (the shortest rotation that does it).
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

/// Solves `chain` (root to effector, validate_chain()) towards `target` (model space, metres).
/// `model` must hold the pose's current model matrices; both are updated.
IkResult solve_ccd_wang1991(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target, const IkSettings& settings,
                            Pose& pose, std::span<glm::mat4> model) noexcept;

}  // namespace kinema::skeleton
