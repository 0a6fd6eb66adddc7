// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Selectively damped least squares: S. R. Buss and J.-S. Kim, "Selectively damped least squares for
// inverse kinematics", Journal of Graphics Tools 10(3), 2005. The Jacobian's singular value
// decomposition J = U S V^T splits each step into one part per singular value; each part's joint
// turn is clamped to gamma_i = min(1, N_i / M_i) gamma_max, where N_i is how far the part moves the
// effectors per unit of error and M_i how far its joint turns would move them, so that parts that
// would spin the joints for little effect are damped hard and the rest not at all. gamma_max = pi/4.
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

/// Solves every effector together (chains may share joints). `model` must hold the pose's current
/// model matrices; both are updated.
IkResult solve_sdls_buss2005(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings, Pose& pose,
                             std::span<glm::mat4> model);

/// One chain, one goal.
IkResult solve_sdls_buss2005(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                             std::span<glm::mat4> model);

}  // namespace kinema::skeleton
