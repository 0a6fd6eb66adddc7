// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Cyclic coordinate descent: L.-C. T. Wang and C. C. Chen, "A combined optimization method for
// solving the inverse kinematics problem of mechanical manipulators", IEEE Transactions on Robotics
// and Automation 7(4), 1991. Each sweep turns every joint from the one next to the effector back to
// the root so that the effector points at the target (the shortest rotation that does it), less the
// joint's stiffness and clamped to its limit; an orientation goal is given to the effector joint last.
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

/// Solves `chain` (validate_chain()) towards `goal` (model space, metres). `model` must hold the
/// pose's current model matrices; both are updated.
IkResult solve_ccd_wang1991(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                            std::span<glm::mat4> model) noexcept;

}  // namespace kinema::skeleton
