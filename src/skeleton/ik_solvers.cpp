// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_solvers.h"

#include <array>

#include "kinema/skeleton/ik_ccd_wang1991.h"
#include "kinema/skeleton/ik_dls_wampler1986.h"
#include "kinema/skeleton/ik_fabrik_aristidou2011.h"
#include "kinema/skeleton/ik_jacobian_transpose_wolovich1984.h"
#include "kinema/skeleton/ik_sdls_buss2005.h"
#include "kinema/skeleton/ik_two_bone.h"

namespace kinema::skeleton {
namespace {

// Two-bone with the iterative solvers' settings: the same tolerance, the default pole and no softening.
IkResult two_bone(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                  std::span<glm::mat4> model) {
  TwoBoneSettings two;
  two.tolerance = settings.tolerance;
  two.angular_tolerance = settings.angular_tolerance;
  return solve_two_bone(skeleton, chain, goal, two, pose, model);
}

const std::array<IkSolverEntry, 6> kSolvers = {{
    {"ccd", &solve_ccd_wang1991, nullptr, 0},
    {"fabrik", &solve_fabrik_aristidou2011, &solve_fabrik_tree_aristidou2011, 0},
    {"jacobian-transpose", &solve_jacobian_transpose_wolovich1984, &solve_jacobian_transpose_wolovich1984, 0},
    {"dls", &solve_dls_wampler1986, &solve_dls_wampler1986, 0},
    {"sdls", &solve_sdls_buss2005, &solve_sdls_buss2005, 0},
    {"two-bone", &two_bone, nullptr, 3},
}};

std::string names(bool trees_only) {
  std::string out, last;
  for (const IkSolverEntry& s : kSolvers) {
    if (trees_only && s.tree == nullptr) continue;
    if (!last.empty()) out += (out.empty() ? "" : ", ") + last;
    last = std::string(s.name);
  }
  return out.empty() ? last : out + " or " + last;
}

}  // namespace

std::span<const IkSolverEntry> ik_solvers() noexcept { return kSolvers; }

const IkSolverEntry* find_ik_solver(std::string_view name) noexcept {
  for (const IkSolverEntry& s : kSolvers) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string ik_solver_names() { return names(false); }

Result<IkResult> solve_ik(std::string_view solver, const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings,
                          Pose& pose, std::span<glm::mat4> model) {
  const IkSolverEntry* s = find_ik_solver(solver);
  if (s == nullptr) return fail("expected " + ik_solver_names() + ", found \"" + std::string(solver) + "\"");
  if (effectors.empty()) return fail("no effector to solve for");
  if (effectors.size() > 1) {
    if (s->tree == nullptr) return fail("a tree needs a solver of every effector at once (" + names(true) + ")");
    return s->tree(skeleton, effectors, settings, pose, model);
  }
  const IkEffector& e = effectors[0];
  if (s->joints != 0 && e.chain.joints.size() != s->joints) {
    return fail(std::string(s->name) + " IK takes exactly " + std::to_string(s->joints) + " joints, the chain has " +
                std::to_string(e.chain.joints.size()));
  }
  return s->chain(skeleton, e.chain, e.goal, settings, pose, model);
}

}  // namespace kinema::skeleton
