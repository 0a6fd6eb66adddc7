// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_jacobian_transpose_wolovich1984.h"

#include "ik_jacobian.h"

namespace kinema::skeleton {
namespace {

void transpose_step(const detail::JacobianSystem& s, const IkSettings& /*settings*/, std::vector<double>& dtheta) {
  std::vector<double> e = s.e;
  detail::clamp_blocks(e, 0.2 * s.reach);
  detail::transpose_times(s, e, dtheta);  // J^T e
  // J J^T e, and the step length that minimises |e - alpha J J^T e|.
  const auto m = static_cast<std::size_t>(s.rows), n = static_cast<std::size_t>(s.cols);
  double num = 0.0, den = 0.0;
  for (std::size_t a = 0; a < m; ++a) {
    double jjte = 0.0;
    for (std::size_t c = 0; c < n; ++c) jjte += s.j[a * n + c] * dtheta[c];
    num += e[a] * jjte;
    den += jjte * jjte;
  }
  const double alpha = den > 0.0 ? num / den : 0.0;
  for (double& x : dtheta) x *= alpha;
}

}  // namespace

IkResult solve_jacobian_transpose_wolovich1984(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings,
                                               Pose& pose, std::span<glm::mat4> model) {
  return detail::solve_jacobian(skeleton, effectors, settings, &transpose_step, pose, model);
}

IkResult solve_jacobian_transpose_wolovich1984(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings,
                                               Pose& pose, std::span<glm::mat4> model) {
  const IkEffector one{chain, goal, 1.0F};
  return detail::solve_jacobian(skeleton, {&one, 1}, settings, &transpose_step, pose, model);
}

}  // namespace kinema::skeleton
