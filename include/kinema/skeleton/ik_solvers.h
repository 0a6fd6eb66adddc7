// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Every IK solver by the name the command line (`kinema ik --solver`) and the studio use, and one
// call that solves a chain or a tree with the solver named, refusing what that solver cannot do.
#include <span>
#include <string>
#include <string_view>

#include "kinema/core/result.h"
#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

/// One chain towards one goal (every solver's one-chain form).
using IkChainSolver = IkResult (*)(const Skeleton&, const IkChain&, const IkGoal&, const IkSettings&, Pose&, std::span<glm::mat4>);
/// Several effectors at once (a tree).
using IkTreeSolver = IkResult (*)(const Skeleton&, std::span<const IkEffector>, const IkSettings&, Pose&, std::span<glm::mat4>);

struct IkSolverEntry {
  std::string_view name;  ///< "ccd", "fabrik", "jacobian-transpose", "dls", "sdls", "two-bone"
  IkChainSolver chain = nullptr;
  IkTreeSolver tree = nullptr;  ///< null: one chain only
  std::size_t joints = 0;       ///< the chain length it takes (two-bone: 3), 0 for any
};

/// Every solver, in the order the help lists them.
std::span<const IkSolverEntry> ik_solvers() noexcept;

/// The solver of that name, or null.
const IkSolverEntry* find_ik_solver(std::string_view name) noexcept;

/// The names, for messages: "ccd, fabrik, jacobian-transpose, dls, sdls or two-bone".
std::string ik_solver_names();

/// Solves the effectors (one chain, or several for a tree) with the named solver. Errors: an
/// unknown name (`expected ccd, fabrik, ... or two-bone, found "newton"`), a tree for a one-chain
/// solver (`a tree needs a solver of every effector at once (fabrik, ...)`), a chain of another length
/// than the solver takes (`two-bone IK takes exactly 3 joints, the chain has 4`).
Result<IkResult> solve_ik(std::string_view solver, const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings,
                          Pose& pose, std::span<glm::mat4> model);

}  // namespace kinema::skeleton
