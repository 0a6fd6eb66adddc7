// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Jacobian transpose: W. A. Wolovich and H. Elliott, "A computational technique for inverse
// kinematics", 23rd IEEE Conference on Decision and Control, 1984 (and A. Balestrino, G. De Maria
// and L. Sciavicco, "Robust control of robotic manipulators", IFAC 1984). Each step turns the joints
// by alpha J^T e, with the step length alpha = <e, J J^T e> / |J J^T e|^2 that S. R. Buss's notes
// (2004) give, the error clamped to a fifth of the reach per step. Cheap per step, slow to converge:
// the baseline the other Jacobian methods improve on.
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

/// Solves every effector together (chains may share joints). `model` must hold the pose's current
/// model matrices; both are updated.
IkResult solve_jacobian_transpose_wolovich1984(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings,
                                               Pose& pose, std::span<glm::mat4> model);

/// One chain, one goal.
IkResult solve_jacobian_transpose_wolovich1984(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings,
                                               Pose& pose, std::span<glm::mat4> model);

}  // namespace kinema::skeleton
