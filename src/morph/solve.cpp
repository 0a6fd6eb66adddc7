// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/morph/solve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace kinema::morph {
namespace {

// The unit eigenvector of the largest eigenvalue of a symmetric 4 x 4 matrix, by Jacobi rotations.
std::array<double, 4> largest_eigenvector(std::array<std::array<double, 4>, 4> a) {
  std::array<std::array<double, 4>, 4> v{};
  for (int i = 0; i < 4; ++i) v[i][i] = 1.0;
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = 0.0;
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q) off += a[p][q] * a[p][q];
    if (off < 1e-30) break;
    for (int p = 0; p < 4; ++p) {
      for (int q = p + 1; q < 4; ++q) {
        if (std::abs(a[p][q]) < 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 4; ++k) {  // columns p and q
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 4; ++k) {  // rows p and q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 4; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    if (a[i][i] > a[best][best]) best = i;
  }
  return {v[0][best], v[1][best], v[2][best], v[3][best]};
}

// Horn 1987: the rotation and translation carrying points `from` onto `to` in the least-squares sense.
void absolute_orientation(std::span<const glm::vec3> from, std::span<const glm::vec3> to, glm::quat& rotation, glm::vec3& translation) {
  glm::dvec3 cf(0.0), ct(0.0);
  for (std::size_t i = 0; i < from.size(); ++i) {
    cf += glm::dvec3(from[i]);
    ct += glm::dvec3(to[i]);
  }
  cf /= static_cast<double>(from.size());
  ct /= static_cast<double>(from.size());
  double s[3][3] = {};
  for (std::size_t i = 0; i < from.size(); ++i) {
    const glm::dvec3 a = glm::dvec3(from[i]) - cf, b = glm::dvec3(to[i]) - ct;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s[r][c] += a[r] * b[c];
  }
  const double sxx = s[0][0], sxy = s[0][1], sxz = s[0][2], syx = s[1][0], syy = s[1][1], syz = s[1][2], szx = s[2][0], szy = s[2][1], szz = s[2][2];
  const std::array<std::array<double, 4>, 4> n = {{{sxx + syy + szz, syz - szy, szx - sxz, sxy - syx},
                                                  {syz - szy, sxx - syy - szz, sxy + syx, szx + sxz},
                                                  {szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy},
                                                  {sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz}}};
  const auto q = largest_eigenvector(n);  // (w, x, y, z)
  rotation = glm::normalize(glm::quat(static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]), static_cast<float>(q[3])));
  const glm::dvec3 rc = glm::dvec3(glm::dquat(q[0], q[1], q[2], q[3]) * cf);
  translation = glm::vec3(ct - rc);
}

// min 1/2 w^T G w - b^T w with w_j in [0, 1] for j < bounded (the rest free) and those `locked` at 0:
// the primal active-set method for bounds (Nocedal and Wright, "Numerical Optimization", section
// 16.5), each step's problem on the free variables solved by Cholesky. `w` in: a start (clamped),
// out: the minimum. G is n x n, symmetric positive definite.
void box_qp(const std::vector<double>& g, const std::vector<double>& b, std::size_t n, std::size_t bounded, const std::vector<char>& locked,
            std::vector<double>& w) {
  enum : char { kFree, kLower, kUpper };
  std::vector<char> state(n, kFree);
  for (std::size_t j = 0; j < bounded; ++j) {
    w[j] = locked[j] != 0 ? 0.0 : std::clamp(w[j], 0.0, 1.0);
    state[j] = locked[j] != 0 || w[j] <= 0.0 ? kLower : (w[j] >= 1.0 ? kUpper : kFree);
  }
  std::vector<std::size_t> free;
  std::vector<double> l, x, rhs;
  for (std::size_t iteration = 0; iteration < 6 * n + 10; ++iteration) {
    free.clear();
    for (std::size_t j = 0; j < n; ++j) {
      if (state[j] == kFree) free.push_back(j);
    }
    const std::size_t f = free.size();
    if (f > 0) {
      // G_FF x = b_F - G_FB w_B, by Cholesky.
      l.assign(f * f, 0.0);
      rhs.assign(f, 0.0);
      for (std::size_t r = 0; r < f; ++r) {
        double v = b[free[r]];
        for (std::size_t k = 0; k < n; ++k) {
          if (state[k] != kFree) v -= g[free[r] * n + k] * w[k];
        }
        rhs[r] = v;
      }
      bool spd = true;
      for (std::size_t r = 0; r < f && spd; ++r) {
        for (std::size_t c = 0; c <= r; ++c) {
          double v = g[free[r] * n + free[c]];
          for (std::size_t k = 0; k < c; ++k) v -= l[r * f + k] * l[c * f + k];
          if (r == c) {
            if (!(v > 0.0)) {
              spd = false;
              break;
            }
            l[r * f + r] = std::sqrt(v);
          } else {
            l[r * f + c] = v / l[c * f + c];
          }
        }
      }
      if (!spd) return;
      x.assign(f, 0.0);
      for (std::size_t r = 0; r < f; ++r) {
        double v = rhs[r];
        for (std::size_t k = 0; k < r; ++k) v -= l[r * f + k] * x[k];
        x[r] = v / l[r * f + r];
      }
      for (std::size_t r = f; r-- > 0;) {
        double v = x[r];
        for (std::size_t k = r + 1; k < f; ++k) v -= l[k * f + r] * x[k];
        x[r] = v / l[r * f + r];
      }
      // Towards x as far as the bounds allow; the first bound met binds.
      double alpha = 1.0;
      std::size_t blocking = f;
      for (std::size_t r = 0; r < f; ++r) {
        if (free[r] >= bounded) continue;
        const double from = w[free[r]], to = x[r];
        if (to < 0.0 && to < from) {
          const double a = from / (from - to);
          if (a < alpha) {
            alpha = a;
            blocking = r;
          }
        } else if (to > 1.0 && to > from) {
          const double a = (1.0 - from) / (to - from);
          if (a < alpha) {
            alpha = a;
            blocking = r;
          }
        }
      }
      for (std::size_t r = 0; r < f; ++r) {
        const double next = w[free[r]] + alpha * (x[r] - w[free[r]]);
        w[free[r]] = next;
      }
      if (blocking < f) {
        const std::size_t j = free[blocking];
        state[j] = x[blocking] < 0.0 ? kLower : kUpper;
        w[j] = state[j] == kLower ? 0.0 : 1.0;
        continue;
      }
    }
    // At the minimum on this face: free the bound variable whose multiplier has the wrong sign most.
    std::size_t release = n;
    double worst = 1e-13;
    for (std::size_t j = 0; j < bounded; ++j) {
      if (state[j] == kFree || locked[j] != 0) continue;
      double grad = -b[j];
      for (std::size_t k = 0; k < n; ++k) grad += g[j * n + k] * w[k];
      const double wrong = state[j] == kLower ? -grad : grad;  // > 0: moving inwards lowers the objective
      if (wrong > worst) {
        worst = wrong;
        release = j;
      }
    }
    if (release == n) return;
    state[release] = kFree;
  }
}

}  // namespace

Landmarks ict_landmarks(std::span<const std::uint32_t> vertices) {
  Landmarks out;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "landmark%02zu", i);
    out.names.emplace_back(name);
    out.vertices.push_back(vertices[i]);
  }
  return out;
}

std::vector<int> ict_stable_landmarks() { return {27, 28, 29, 30, 36, 39, 42, 45}; }

std::vector<std::pair<int, int>> ict_exclusive_pairs(const BlendShapeSet& shapes) {
  std::vector<std::pair<int, int>> out;
  const std::pair<const char*, const char*> pairs[] = {{"jawLeft", "jawRight"},           {"mouthLeft", "mouthRight"},
                                                       {"eyeLookIn_L", "eyeLookOut_L"},   {"eyeLookIn_R", "eyeLookOut_R"},
                                                       {"eyeLookUp_L", "eyeLookDown_L"},  {"eyeLookUp_R", "eyeLookDown_R"}};
  for (const auto& [a, b] : pairs) {
    const int i = shapes.find(a), j = shapes.find(b);
    if (i >= 0 && j >= 0) out.emplace_back(i, j);
  }
  return out;
}

std::vector<glm::vec3> landmark_positions(const BlendShapeSet& shapes, const Landmarks& landmarks, std::span<const float> weights) {
  std::vector<float> p(3 * shapes.vertex_count());
  shapes.evaluate(weights, p);
  std::vector<glm::vec3> out;
  for (const std::uint32_t v : landmarks.vertices) out.emplace_back(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
  return out;
}

Result<FaceSolver> FaceSolver::build(const BlendShapeSet& shapes, const Landmarks& landmarks, const SolveSettings& settings) {
  if (landmarks.names.size() != landmarks.vertices.size()) return fail("landmarks: " + std::to_string(landmarks.names.size()) + " names for " + std::to_string(landmarks.vertices.size()) + " vertices");
  for (std::size_t i = 0; i < landmarks.vertices.size(); ++i) {
    if (landmarks.vertices[i] >= shapes.vertex_count()) {
      return fail("landmarks[" + std::to_string(i) + "] (" + landmarks.names[i] + "): vertex " + std::to_string(landmarks.vertices[i]) + " of " +
                  std::to_string(shapes.vertex_count()));
    }
  }
  if (!settings.stable.empty() && settings.stable.size() < 3) return fail("stable: the rigid alignment needs three landmarks or more");
  for (const int s : settings.stable) {
    if (s < 0 || s >= static_cast<int>(landmarks.vertices.size())) return fail("stable: landmark " + std::to_string(s) + " does not exist");
  }
  if (!(settings.tikhonov >= 0.0F) || !(settings.smoothness >= 0.0F)) return fail("tikhonov and smoothness must be 0 or more");
  FaceSolver out;
  out.shapes_ = &shapes;
  out.landmarks_ = landmarks;
  out.settings_ = settings;
  const std::size_t n = shapes.shape_count(), m = landmarks.vertices.size();
  out.partner_.assign(n, -1);
  for (const auto& [a, b] : settings.exclusive) {
    if (a < 0 || b < 0 || a >= static_cast<int>(n) || b >= static_cast<int>(n) || a == b) {
      return fail("exclusive: the pair (" + std::to_string(a) + ", " + std::to_string(b) + ") is not two shapes");
    }
    if (out.partner_[static_cast<std::size_t>(a)] >= 0 || out.partner_[static_cast<std::size_t>(b)] >= 0) {
      return fail("exclusive: shape " + shapes.name(static_cast<std::size_t>(out.partner_[static_cast<std::size_t>(a)] >= 0 ? a : b)) + " is in two pairs");
    }
    out.partner_[static_cast<std::size_t>(a)] = b;
    out.partner_[static_cast<std::size_t>(b)] = a;
  }
  // The landmarks on the neutral face, and each shape's displacement there (one shape at a time).
  std::vector<float> zero(n, 0.0F);
  out.neutral_ = landmark_positions(shapes, landmarks, zero);
  out.displacement_.assign(m * n, glm::vec3(0.0F));
  for (std::size_t j = 0; j < n; ++j) {
    if (shapes.is_corrective(j)) continue;  // driven by the others: not a variable
    std::vector<float> w = zero;
    w[j] = 1.0F;
    const auto at = landmark_positions(shapes, landmarks, w);
    for (std::size_t i = 0; i < m; ++i) out.displacement_[i * n + j] = at[i] - out.neutral_[i];
  }
  out.gram_.assign(n * n, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    const glm::vec3* row = out.displacement_.data() + i * n;
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t k = 0; k < n; ++k) out.gram_[j * n + k] += glm::dot(glm::dvec3(row[j]), glm::dvec3(row[k]));
    }
  }
  return out;
}

std::vector<int> FaceSolver::unobservable() const {
  std::vector<int> out;
  const std::size_t n = shapes_->shape_count(), m = landmarks_.vertices.size();
  for (std::size_t j = 0; j < n; ++j) {
    float most = 0.0F;
    for (std::size_t i = 0; i < m; ++i) most = std::max(most, glm::length(displacement_[i * n + j]));
    if (most < 1e-5F) out.push_back(static_cast<int>(j));
  }
  return out;
}

// The weights for fixed normal equations (G, b), from `w` (in: a start; out: the minimum): the
// bounded problem solved by active sets, each exclusive pair's weaker side then held at 0 and solved
// again, and projected coordinate descent polishing what that leaves (each pair one signed variable).
int FaceSolver::solve_weights(const std::vector<double>& g, const std::vector<double>& b, std::vector<double>& w) const {
  const std::size_t shapes = shapes_->shape_count(), n = w.size();  // the shapes' weights, then free variables
  std::vector<double> grad(n, 0.0);
  std::vector<char> locked(n, 0);
  for (std::size_t j = 0; j < shapes; ++j) locked[j] = shapes_->is_corrective(j) ? 1 : 0;
  box_qp(g, b, n, shapes, locked, w);
  bool both = false;
  for (std::size_t j = 0; j < shapes; ++j) {
    const int p = partner_[j];
    if (p < 0 || static_cast<std::size_t>(p) < j || w[j] == 0.0 || w[static_cast<std::size_t>(p)] == 0.0) continue;
    locked[w[j] < w[static_cast<std::size_t>(p)] ? j : static_cast<std::size_t>(p)] = 1;
    both = true;
  }
  if (both) box_qp(g, b, n, shapes, locked, w);
  for (std::size_t j = 0; j < n; ++j) {
    double s = -b[j];
    for (std::size_t k = 0; k < n; ++k) s += g[j * n + k] * w[k];
    grad[j] = s;
  }
  const auto move = [&](std::size_t j, double to) {
    const double delta = to - w[j];
    if (delta == 0.0) return 0.0;
    w[j] = to;
    for (std::size_t k = 0; k < n; ++k) grad[k] += g[k * n + j] * delta;
    return std::abs(delta);
  };
  int sweep = 0;
  for (; sweep < settings_.max_sweeps; ++sweep) {
    double largest = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      if ((j < shapes && shapes_->is_corrective(j)) || !(g[j * n + j] > 0.0)) continue;
      const int p = j < shapes ? partner_[j] : -1;
      if (p < 0) {
        // r = b_j - sum_{k != j} G_jk w_k = G_jj w_j - grad_j
        const double r = g[j * n + j] * w[j] - grad[j], to = r / g[j * n + j];
        largest = std::max(largest, move(j, j < shapes ? std::clamp(to, 0.0, 1.0) : to));
        continue;
      }
      const auto k = static_cast<std::size_t>(p);
      if (k < j) continue;  // the pair is taken at its first shape
      // Each shape of the pair alone, the other at 0: the better of the two.
      const double gjj = g[j * n + j], gkk = g[k * n + k], gjk = g[j * n + k];
      const double rj = gjj * w[j] - grad[j] + gjk * w[k];  // b_j - sum over the rest
      const double rk = gkk * w[k] - grad[k] + gjk * w[j];
      const double aj = gjj > 0.0 ? std::clamp(rj / gjj, 0.0, 1.0) : 0.0, ak = gkk > 0.0 ? std::clamp(rk / gkk, 0.0, 1.0) : 0.0;
      const double fj = 0.5 * gjj * aj * aj - rj * aj, fk = 0.5 * gkk * ak * ak - rk * ak;
      if (fj <= fk) {
        largest = std::max(largest, move(k, 0.0));
        largest = std::max(largest, move(j, aj));
      } else {
        largest = std::max(largest, move(j, 0.0));
        largest = std::max(largest, move(k, ak));
      }
    }
    if (largest < settings_.tolerance) {
      ++sweep;
      break;
    }
  }
  return sweep;
}

Result<FrameSolve> FaceSolver::solve_frame(std::span<const glm::vec3> markers, std::span<const std::uint8_t> present, std::span<const float> previous) const {
  const std::size_t n = shapes_->shape_count(), m = landmarks_.vertices.size();
  if (markers.size() != m || present.size() != m) return fail("solve_frame: one marker position and presence per landmark expected");
  FrameSolve out;
  const bool smooth = previous.size() == n && settings_.smoothness > 0.0F;
  const bool rigid = !settings_.stable.empty();
  const std::size_t vars = n + (rigid ? 6 : 0);  // the weights, then a small turn and a move of the head
  std::vector<double> w(vars, 0.0);
  for (std::size_t j = 0; j < n; ++j) w[j] = previous.size() == n ? std::clamp(static_cast<double>(previous[j]), 0.0, 1.0) : 0.0;
  const auto fitted = [&](std::size_t i) {  // a landmark where the weights put it, in the face's frame
    glm::dvec3 p(neutral_[i]);
    for (std::size_t j = 0; j < n; ++j) p += glm::dvec3(displacement_[i * n + j]) * w[j];
    return p;
  };
  glm::dquat rotation(1.0, 0.0, 0.0, 0.0);
  glm::dvec3 translation(0.0);
  if (rigid) {
    // A start for the head: the stable landmarks of the face as the previous weights have it.
    std::vector<glm::vec3> from, to;
    for (const int s : settings_.stable) {
      if (present[static_cast<std::size_t>(s)] == 0) continue;
      from.emplace_back(fitted(static_cast<std::size_t>(s)));
      to.push_back(markers[static_cast<std::size_t>(s)]);
    }
    if (from.size() < 3) return fail("solve_frame: " + std::to_string(from.size()) + " stable landmarks present; the head's motion needs three");
    glm::quat q;
    glm::vec3 t;
    absolute_orientation(from, to, q, t);
    rotation = glm::dquat(q);
    translation = glm::dvec3(t);
  }
  // Gauss-Newton on the head's motion and the weights together: with the markers brought into the
  // face's frame by the current motion (d_i = R^T (m_i - t) - n_i), each landmark's row is
  //   B_i w - [p_i]x dtheta + dt = d_i
  // (p_i the landmark as the current weights put it; dtheta, dt a further turn and move in the
  // face's frame), solved with every weight in [0, 1]; the motion is updated and the step repeated.
  // The weights' block of the normal equations, B^T B over the present landmarks, does not change
  // from round to round: the whole face's (made once in build()) less the missing landmarks'.
  std::vector<double> gram(gram_);
  for (std::size_t i = 0; i < m; ++i) {
    if (present[i] != 0) continue;
    const glm::vec3* row = displacement_.data() + i * n;
    for (std::size_t j = 0; j < n; ++j) {
      if (row[j] == glm::vec3(0.0F)) continue;
      for (std::size_t k = 0; k < n; ++k) gram[j * n + k] -= glm::dot(glm::dvec3(row[j]), glm::dvec3(row[k]));
    }
  }
  std::vector<double> g(vars * vars), b(vars);
  std::vector<glm::dvec3> local(m);
  for (int round = 0; round < 20; ++round) {
    const glm::dquat back = glm::conjugate(rotation);
    for (std::size_t i = 0; i < m; ++i) local[i] = back * (glm::dvec3(markers[i]) - translation);
    std::fill(g.begin(), g.end(), 0.0);
    std::fill(b.begin(), b.end(), 0.0);
    for (std::size_t j = 0; j < n; ++j) std::copy_n(gram.begin() + static_cast<std::ptrdiff_t>(j * n), n, g.begin() + static_cast<std::ptrdiff_t>(j * vars));
    for (std::size_t i = 0; i < m; ++i) {
      if (present[i] == 0) continue;
      const glm::dvec3 d = local[i] - glm::dvec3(neutral_[i]);
      const glm::vec3* shape = displacement_.data() + i * n;
      for (std::size_t j = 0; j < n; ++j) b[j] += glm::dot(glm::dvec3(shape[j]), d);
      if (!rigid) continue;
      // The motion's columns for this landmark's three rows: (dtheta x p)_c and dt_c, p where the
      // weights put it; their products with the shapes' columns and with each other.
      const glm::dvec3 p = fitted(i);
      const double r[3][6] = {{0.0, p.z, -p.y, 1.0, 0.0, 0.0}, {-p.z, 0.0, p.x, 0.0, 1.0, 0.0}, {p.y, -p.x, 0.0, 0.0, 0.0, 1.0}};
      for (int c = 0; c < 3; ++c) {
        for (std::size_t a = 0; a < 6; ++a) {
          const double ra = r[c][a];
          if (ra == 0.0) continue;
          b[n + a] += ra * d[c];
          for (std::size_t j = 0; j < n; ++j) {
            const double x = ra * shape[j][c];
            g[(n + a) * vars + j] += x;
            g[j * vars + n + a] += x;
          }
          for (std::size_t k = 0; k < 6; ++k) g[(n + a) * vars + n + k] += ra * r[c][k];
        }
      }
    }
    const double ridge = settings_.tikhonov + (smooth ? settings_.smoothness : 0.0F);
    for (std::size_t j = 0; j < n; ++j) {
      g[j * vars + j] += ridge;
      if (smooth) b[j] += settings_.smoothness * previous[j];
    }
    for (std::size_t k = n; k < vars; ++k) {
      g[k * vars + k] += 1e-12;  // (keeps the motion's block definite with few markers)
      w[k] = 0.0;
    }
    const std::vector<double> before(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(n));
    out.sweeps += solve_weights(g, b, w);
    double change = 0.0;
    for (std::size_t j = 0; j < n; ++j) change = std::max(change, std::abs(w[j] - before[j]));
    if (!rigid) break;
    const glm::dvec3 turn(w[n], w[n + 1], w[n + 2]), move(w[n + 3], w[n + 4], w[n + 5]);
    const double angle = glm::length(turn);
    const glm::dquat dq = angle > 0.0 ? glm::angleAxis(angle, turn / angle) : glm::dquat(1.0, 0.0, 0.0, 0.0);
    translation += rotation * move;
    rotation = glm::normalize(rotation * dq);
    if (angle < 1e-7 && glm::length(move) < 1e-7 && change < 1e-6) break;  // (0.1 um at the face, a millionth of a weight)
  }
  out.head_rotation = glm::quat(rotation);
  out.head_translation = glm::vec3(translation);
  out.weights.assign(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(n));
  // The fit: each present landmark's distance from its marker.
  const glm::dquat back = glm::conjugate(rotation);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (present[i] == 0) continue;
    const glm::dvec3 e = fitted(i) - back * (glm::dvec3(markers[i]) - translation);
    sum += glm::dot(e, e);
    ++count;
  }
  out.rms = count > 0 ? static_cast<float>(std::sqrt(sum / static_cast<double>(count))) : 0.0F;
  return out;
}

Result<std::vector<FrameSolve>> FaceSolver::solve(const MarkerTrack& track) const {
  const std::size_t m = landmarks_.vertices.size();
  std::vector<int> landmark_of(track.marker_count(), -1);
  for (std::size_t k = 0; k < track.marker_count(); ++k) {
    for (std::size_t i = 0; i < m; ++i) {
      if (landmarks_.names[i] == track.names[k]) landmark_of[k] = static_cast<int>(i);
    }
    if (landmark_of[k] < 0) return fail("marker \"" + track.names[k] + "\": the face has no landmark of that name");
  }
  std::vector<FrameSolve> out;
  std::vector<glm::vec3> markers(m);
  std::vector<std::uint8_t> present(m);
  for (std::size_t f = 0; f < track.frame_count(); ++f) {
    std::fill(present.begin(), present.end(), 0);
    for (std::size_t k = 0; k < track.marker_count(); ++k) {
      const std::size_t i = f * track.marker_count() + k;
      if (track.present[i] == 0) continue;
      markers[static_cast<std::size_t>(landmark_of[k])] = track.positions[i];
      present[static_cast<std::size_t>(landmark_of[k])] = 1;
    }
    auto frame = solve_frame(markers, present, out.empty() ? std::span<const float>() : std::span<const float>(out.back().weights));
    if (!frame) return fail("frame " + std::to_string(f) + " (" + std::to_string(track.times[f]) + " s): " + frame.error().message);
    out.push_back(std::move(*frame));
  }
  return out;
}

}  // namespace kinema::morph
