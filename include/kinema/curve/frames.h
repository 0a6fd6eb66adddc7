// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Curvature and moving frames along curves. Frenet frames follow the curve's own curvature and
// flip at inflections and vanish on straight parts; rotation-minimising frames (Wang, Juettler,
// Zheng and Liu 2008, "Computation of rotation minimizing frames", the double reflection method)
// turn as little as possible about the tangent and suit camera paths, extrusions and objects that
// follow a path.
#include <cmath>
#include <span>
#include <vector>

#include "kinema/curve/types.h"

namespace kinema::curve {

/// Curvature |c' x c''| / |c'|^3 from the first two derivatives (0 in 1D or where c' = 0).
template <int D>
double curvature(const VecN<D>& d1, const VecN<D>& d2) noexcept {
  double cross = 0.0;
  if constexpr (D == 2) {
    cross = std::abs(d1.x * d2.y - d1.y * d2.x);
  } else if constexpr (D == 3) {
    cross = glm::length(glm::cross(d1, d2));
  } else {
    return 0.0;
  }
  const double speed = glm::length(d1);
  return speed > 0.0 ? cross / (speed * speed * speed) : 0.0;
}

/// An orthonormal frame at a point of a 3D curve.
struct Frame {
  Vec3 position{0.0};  ///< Point of the curve.
  Vec3 tangent{0.0};   ///< Unit tangent, along dc/du.
  Vec3 normal{0.0};    ///< Unit normal.
  Vec3 binormal{0.0};  ///< tangent x normal.
};

namespace detail {
inline Vec3 any_perpendicular(const Vec3& t) {
  const Vec3 axis = std::abs(t.y) < 0.9 ? Vec3(0.0, 1.0, 0.0) : Vec3(1.0, 0.0, 0.0);
  return glm::normalize(glm::cross(glm::cross(t, axis), t));
}
}  // namespace detail

/// The Frenet frame at u: normal toward the centre of curvature. Where the curvature vanishes the
/// normal is any vector perpendicular to the tangent (the Frenet frame is undefined there).
template <class C>
Frame frenet_frame(const C& curve, double u) {
  Frame f;
  f.position = curve.evaluate(u);
  const Vec3 d1 = curve.derivative(u), d2 = curve.second_derivative(u);
  f.tangent = glm::normalize(d1);
  const Vec3 b = glm::cross(d1, d2);
  const double lb = glm::length(b);
  if (lb > 1e-12 * glm::dot(d1, d1)) {
    f.binormal = b / lb;
    f.normal = glm::cross(f.binormal, f.tangent);
  } else {
    f.normal = detail::any_perpendicular(f.tangent);
    f.binormal = glm::cross(f.tangent, f.normal);
  }
  return f;
}

/// Rotation-minimising frames at the parameters u (increasing), starting from the normal
/// `initial_normal` (projected to be perpendicular to the first tangent), by double reflection.
template <class C>
std::vector<Frame> rotation_minimizing_frames(const C& curve, std::span<const double> u, Vec3 initial_normal) {
  std::vector<Frame> frames(u.size());
  if (u.empty()) return frames;
  Frame& f0 = frames[0];
  f0.position = curve.evaluate(u[0]);
  f0.tangent = glm::normalize(curve.derivative(u[0]));
  Vec3 r = initial_normal - glm::dot(initial_normal, f0.tangent) * f0.tangent;
  f0.normal = glm::length(r) > 1e-12 ? glm::normalize(r) : detail::any_perpendicular(f0.tangent);
  f0.binormal = glm::cross(f0.tangent, f0.normal);
  for (std::size_t i = 1; i < u.size(); ++i) {
    const Frame& a = frames[i - 1];
    Frame& b = frames[i];
    b.position = curve.evaluate(u[i]);
    b.tangent = glm::normalize(curve.derivative(u[i]));
    // Reflect the frame in the plane bisecting the two points, then in the plane that maps the
    // reflected tangent onto the new tangent.
    const Vec3 v1 = b.position - a.position;
    const double c1 = glm::dot(v1, v1);
    Vec3 rl = a.normal, tl = a.tangent;
    if (c1 > 0.0) {
      rl = a.normal - (2.0 / c1) * glm::dot(v1, a.normal) * v1;
      tl = a.tangent - (2.0 / c1) * glm::dot(v1, a.tangent) * v1;
    }
    const Vec3 v2 = b.tangent - tl;
    const double c2 = glm::dot(v2, v2);
    Vec3 n = c2 > 0.0 ? rl - (2.0 / c2) * glm::dot(v2, rl) * v2 : rl;
    n = n - glm::dot(n, b.tangent) * b.tangent;
    b.normal = glm::normalize(n);
    b.binormal = glm::cross(b.tangent, b.normal);
  }
  return frames;
}

}  // namespace kinema::curve
