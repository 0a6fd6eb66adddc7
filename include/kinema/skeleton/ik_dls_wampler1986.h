// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Damped least squares: C. W. Wampler, "Manipulator inverse kinematic solutions based on vector
// formulations and damped least-squares methods", IEEE Transactions on Systems, Man, and Cybernetics
// 16(1), 1986; Y. Nakamura and H. Hanafusa, "Inverse kinematic solutions with singularity robustness
// for robot manipulator control", Journal of Dynamic Systems, Measurement, and Control 108(3), 1986.
// Each step turns the joints by J^T (J J^T + lambda^2 I)^-1 e: least squares where the chain is
// well conditioned, damped near singularities (a straight chain, a target at full reach). lambda is
// IkSettings::damping times the reach; the error is clamped to a fifth of the reach and the step to a
// quarter turn per joint angle, as in Buss's notes.
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

/// Solves every effector together (chains may share joints). `model` must hold the pose's current
/// model matrices; both are updated.
IkResult solve_dls_wampler1986(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings, Pose& pose,
                               std::span<glm::mat4> model);

/// One chain, one goal.
IkResult solve_dls_wampler1986(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                               std::span<glm::mat4> model);

}  // namespace kinema::skeleton
