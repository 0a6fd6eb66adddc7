// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_dls_wampler1986.h"

#include <cmath>

#include "ik_jacobian.h"

namespace kinema::skeleton {
namespace {

// Solves A y = b in place for a symmetric positive definite A (m x m) by Cholesky.
void cholesky_solve(std::vector<double>& a, std::vector<double>& b, std::size_t m) {
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < i; ++k) a[i * m + i] -= a[i * m + k] * a[i * m + k];
    a[i * m + i] = std::sqrt(a[i * m + i]);
    for (std::size_t r = i + 1; r < m; ++r) {
      for (std::size_t k = 0; k < i; ++k) a[r * m + i] -= a[r * m + k] * a[i * m + k];
      a[r * m + i] /= a[i * m + i];
    }
  }
  for (std::size_t i = 0; i < m; ++i) {  // L z = b
    for (std::size_t k = 0; k < i; ++k) b[i] -= a[i * m + k] * b[k];
    b[i] /= a[i * m + i];
  }
  for (std::size_t i = m; i-- > 0;) {  // L^T y = z
    for (std::size_t k = i + 1; k < m; ++k) b[i] -= a[k * m + i] * b[k];
    b[i] /= a[i * m + i];
  }
}

void dls_step(const detail::JacobianSystem& s, const IkSettings& settings, std::vector<double>& dtheta) {
  std::vector<double> y = s.e;
  detail::clamp_blocks(y, 0.2 * s.reach);
  std::vector<double> a;
  detail::gram(s, a);
  const auto m = static_cast<std::size_t>(s.rows);
  const double lambda = static_cast<double>(settings.damping) * s.reach;
  for (std::size_t i = 0; i < m; ++i) a[i * m + i] += lambda * lambda;
  cholesky_solve(a, y, m);
  detail::transpose_times(s, y, dtheta);
  detail::clamp_max_abs(dtheta, 3.14159265358979 / 4.0);
}

}  // namespace

IkResult solve_dls_wampler1986(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings, Pose& pose,
                               std::span<glm::mat4> model) {
  return detail::solve_jacobian(skeleton, effectors, settings, &dls_step, pose, model);
}

IkResult solve_dls_wampler1986(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                               std::span<glm::mat4> model) {
  const IkEffector one{chain, goal, 1.0F};
  return detail::solve_jacobian(skeleton, {&one, 1}, settings, &dls_step, pose, model);
}

}  // namespace kinema::skeleton
