// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// FABRIK, forward and backward reaching inverse kinematics: A. Aristidou and J. Lasenby, "FABRIK:
// A fast, iterative solver for the Inverse Kinematics problem", Graphical Models 73(5), 2011,
// Algorithm 1. Joint positions are moved along lines (backward from the target, forward from the
// root, keeping every bone's length); an unreachable target lays the chain out straight towards it.
// The positions are then turned back into rotations, joint by joint from the root, each by the
// shortest rotation that points its bone at its new child position (so each joint keeps its twist).
// Joint limits: the limited rotations are taken after every iteration and the next iteration starts
// from the positions they give (rather than the paper's projection onto cones in position space,
// which knows only ball joints); an orientation goal is given to the effector joint last.
#include <span>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

/// Solves `chain` (validate_chain()) towards `goal` (model space, metres). `model` must hold the
/// pose's current model matrices; both are updated.
IkResult solve_fabrik_aristidou2011(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                                    std::span<glm::mat4> model) noexcept;

}  // namespace kinema::skeleton

namespace kinema::skeleton {

/// FABRIK with several end effectors on a tree (the paper's section 4.2, "multiple end effectors"):
/// the backward stage runs from every effector towards the root, and where branches meet (a
/// sub-base) the joint takes the centroid of the positions its branches ask for; the forward stage
/// runs from the root out to every effector. Each iteration's positions become rotations from the
/// root (a joint with several branches turns by the rotation that best carries its children's
/// directions onto the wanted ones), and the next iteration starts from the pose's real positions.
/// The chains must share the root (effectors[k].chain.joints[0]); limits apply as in the one-chain
/// solver; orientation goals are given to each effector joint last. `error` is the largest effector's.
IkResult solve_fabrik_tree_aristidou2011(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings,
                                         Pose& pose, std::span<glm::mat4> model);

}  // namespace kinema::skeleton
