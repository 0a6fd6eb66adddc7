// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The Jacobian solvers' shared loop (internal): build the Jacobian of every effector's position (and
// orientation, where its goal has one) with respect to the chains' joint angles, let the method turn
// it into angle changes, apply them (less stiffness, within limits), and repeat. A joint with a hinge
// limit has one angle (about its hinge axis); any other has three (about the model axes), as in S. R.
// Buss, "Introduction to inverse kinematics with Jacobian transpose, pseudoinverse and damped least
// squares methods", 2004. The methods live in ik_jacobian_transpose_wolovich1984.cpp,
// ik_dls_wampler1986.cpp and ik_sdls_buss2005.cpp.
#include <span>
#include <vector>

#include "kinema/skeleton/ik.h"

namespace kinema::skeleton::detail {

/// J (rows x cols, row major) and the error e, in blocks of three rows: each effector's position
/// (metres), then its orientation if its goal has one (radians times the reach, so that a radian
/// weighs as much as the chain is long). Rows are multiplied by the effector's weight.
struct JacobianSystem {
  int rows = 0, cols = 0;
  std::vector<double> j;
  std::vector<double> e;
  double reach = 1.0;  ///< Metres: the longest chain's length.
};

/// A method: angle changes (cols) from the system.
using JacobianStep = void (*)(const JacobianSystem& system, const IkSettings& settings, std::vector<double>& dtheta);

IkResult solve_jacobian(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings, JacobianStep step,
                        Pose& pose, std::span<glm::mat4> model);

/// Shared linear algebra, on small dense matrices.
/// out = J J^T (rows x rows).
void gram(const JacobianSystem& s, std::vector<double>& out);
/// out = J^T y (cols).
void transpose_times(const JacobianSystem& s, std::span<const double> y, std::vector<double>& out);
/// Scales each block of three entries of v down to at most `length` long.
void clamp_blocks(std::vector<double>& v, double length);
/// Scales v down so that no entry exceeds `limit` in magnitude.
void clamp_max_abs(std::span<double> v, double limit);

}  // namespace kinema::skeleton::detail
