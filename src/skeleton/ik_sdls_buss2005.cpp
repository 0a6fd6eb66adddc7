// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_sdls_buss2005.h"

#include <algorithm>
#include <cmath>

#include "ik_jacobian.h"

namespace kinema::skeleton {
namespace {

constexpr double kGammaMax = 3.14159265358979 / 4.0;

// Eigenvalues (the diagonal of a, on return) and eigenvectors (the columns of v) of the symmetric
// m x m matrix a, by cyclic Jacobi rotations.
void jacobi_eigen(std::vector<double>& a, std::vector<double>& v, std::size_t m) {
  v.assign(m * m, 0.0);
  for (std::size_t i = 0; i < m; ++i) v[i * m + i] = 1.0;
  double scale = 0.0;
  for (std::size_t i = 0; i < m * m; ++i) scale += a[i] * a[i];
  for (int sweep = 0; sweep < 60; ++sweep) {
    double off = 0.0;
    for (std::size_t p = 0; p < m; ++p) {
      for (std::size_t q = p + 1; q < m; ++q) off += a[p * m + q] * a[p * m + q];
    }
    if (off <= 1e-28 * scale) return;
    for (std::size_t p = 0; p < m; ++p) {
      for (std::size_t q = p + 1; q < m; ++q) {
        const double apq = a[p * m + q];
        if (apq == 0.0) continue;
        const double theta = (a[q * m + q] - a[p * m + p]) / (2.0 * apq);
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (std::size_t k = 0; k < m; ++k) {  // columns p and q
          const double akp = a[k * m + p], akq = a[k * m + q];
          a[k * m + p] = c * akp - s * akq;
          a[k * m + q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < m; ++k) {  // rows p and q
          const double apk = a[p * m + k], aqk = a[q * m + k];
          a[p * m + k] = c * apk - s * aqk;
          a[q * m + k] = s * apk + c * aqk;
        }
        for (std::size_t k = 0; k < m; ++k) {
          const double vkp = v[k * m + p], vkq = v[k * m + q];
          v[k * m + p] = c * vkp - s * vkq;
          v[k * m + q] = s * vkp + c * vkq;
        }
      }
    }
  }
}

void sdls_step(const detail::JacobianSystem& s, const IkSettings& /*settings*/, std::vector<double>& dtheta) {
  const auto m = static_cast<std::size_t>(s.rows), n = static_cast<std::size_t>(s.cols);
  std::vector<double> g, u;
  detail::gram(s, g);
  jacobi_eigen(g, u, m);
  double largest = 0.0;
  for (std::size_t i = 0; i < m; ++i) largest = std::max(largest, g[i * m + i]);
  // rho: for each column, the summed lengths of its three-row blocks (how far a unit turn of that
  // angle moves each effector).
  std::vector<double> rho(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t b = 0; b < m; b += 3) {
      double l2 = 0.0;
      for (std::size_t k = 0; k < 3; ++k) l2 += s.j[(b + k) * n + c] * s.j[(b + k) * n + c];
      rho[c] += std::sqrt(l2);
    }
  }
  dtheta.assign(n, 0.0);
  std::vector<double> ui(m), vi, phi(n);
  for (std::size_t i = 0; i < m; ++i) {
    const double sigma2 = g[i * m + i];
    if (!(sigma2 > 1e-12 * largest) || !(sigma2 > 0.0)) continue;  // rank-deficient direction
    const double sigma = std::sqrt(sigma2);
    for (std::size_t k = 0; k < m; ++k) ui[k] = u[k * m + i];
    detail::transpose_times(s, ui, vi);
    for (double& x : vi) x /= sigma;  // v_i = J^T u_i / sigma_i
    double alpha = 0.0, big_n = 0.0, big_m = 0.0;
    for (std::size_t k = 0; k < m; ++k) alpha += ui[k] * s.e[k];
    for (std::size_t b = 0; b < m; b += 3) big_n += std::sqrt(ui[b] * ui[b] + ui[b + 1] * ui[b + 1] + ui[b + 2] * ui[b + 2]);
    for (std::size_t c = 0; c < n; ++c) big_m += std::abs(vi[c]) * rho[c];
    big_m /= sigma;
    const double gamma = std::min(1.0, big_m > 0.0 ? big_n / big_m : 1.0) * kGammaMax;
    for (std::size_t c = 0; c < n; ++c) phi[c] = alpha / sigma * vi[c];
    detail::clamp_max_abs(phi, gamma);
    for (std::size_t c = 0; c < n; ++c) dtheta[c] += phi[c];
  }
  detail::clamp_max_abs(dtheta, kGammaMax);
}

}  // namespace

IkResult solve_sdls_buss2005(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings, Pose& pose,
                             std::span<glm::mat4> model) {
  return detail::solve_jacobian(skeleton, effectors, settings, &sdls_step, pose, model);
}

IkResult solve_sdls_buss2005(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                             std::span<glm::mat4> model) {
  const IkEffector one{chain, goal, 1.0F};
  return detail::solve_jacobian(skeleton, {&one, 1}, settings, &sdls_step, pose, model);
}

}  // namespace kinema::skeleton
