// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Exact conversions among the cubic segment forms. Each form is a cubic polynomial in u on [0, 1]
// written in another basis, so a conversion is a fixed 4x4 change of basis: converted segments
// trace the same curve, with the same parametrisation, up to rounding.
#include <array>

#include "kinema/curve/bezier.h"
#include "kinema/curve/hermite.h"

namespace kinema::curve {

/// Hermite to Bezier: b0 = p0, b1 = p0 + m0/3, b2 = p1 - m1/3, b3 = p1.
template <int D>
CubicBezier<D> to_bezier(const HermiteSegment<D>& h) noexcept {
  return {h.p0, h.p0 + h.m0 / 3.0, h.p1 - h.m1 / 3.0, h.p1};
}

/// Bezier to Hermite: m0 = 3 (b1 - b0), m1 = 3 (b3 - b2).
template <int D>
HermiteSegment<D> to_hermite(const CubicBezier<D>& b) noexcept {
  const auto& p = b.control_points();
  return {p[0], 3.0 * (p[1] - p[0]), p[3], 3.0 * (p[3] - p[2])};
}

/// The knot interval |p_{i+1} - p_i|^alpha of Catmull-Rom parametrisation (alpha 0: uniform,
/// 0.5: centripetal, 1: chordal).
template <int D>
double catmull_rom_interval(const VecN<D>& a, const VecN<D>& b, double alpha) noexcept {
  return alpha == 0.0 ? 1.0 : std::pow(glm::length(b - a), alpha);
}

/// The Catmull-Rom segment from p1 to p2 with neighbours p0 and p3 and parameter alpha, as a Hermite
/// segment over u in [0, 1]. With knot intervals d0, d1, d2 (catmull_rom_interval), the tangents
/// of the Barry-Goldman pyramid are (Yuksel, Schaefer and Keyser 2011)
///   m1 = d1 [(p1 - p0)/d0 - (p2 - p0)/(d0 + d1) + (p2 - p1)/d1]
///   m2 = d1 [(p2 - p1)/d1 - (p3 - p1)/(d1 + d2) + (p3 - p2)/d2]
/// which for alpha = 0 are the classic (p2 - p0)/2 and (p3 - p1)/2. Intervals must be non-zero
/// (no two consecutive points equal when alpha > 0).
template <int D>
HermiteSegment<D> catmull_rom_to_hermite(const VecN<D>& p0, const VecN<D>& p1, const VecN<D>& p2,
                                         const VecN<D>& p3, double alpha) noexcept {
  const double d0 = catmull_rom_interval<D>(p0, p1, alpha);
  const double d1 = catmull_rom_interval<D>(p1, p2, alpha);
  const double d2 = catmull_rom_interval<D>(p2, p3, alpha);
  const VecN<D> m1 = d1 * ((p1 - p0) / d0 - (p2 - p0) / (d0 + d1) + (p2 - p1) / d1);
  const VecN<D> m2 = d1 * ((p2 - p1) / d1 - (p3 - p1) / (d1 + d2) + (p3 - p2) / d2);
  return {p1, m1, p2, m2};
}

/// The uniform cubic B-spline segment of control points q0..q3 as a Bezier:
/// b0 = (q0 + 4 q1 + q2)/6, b1 = (2 q1 + q2)/3, b2 = (q1 + 2 q2)/3, b3 = (q1 + 4 q2 + q3)/6.
template <int D>
CubicBezier<D> uniform_bspline_to_bezier(const VecN<D>& q0, const VecN<D>& q1, const VecN<D>& q2,
                                         const VecN<D>& q3) noexcept {
  return {(q0 + 4.0 * q1 + q2) / 6.0, (2.0 * q1 + q2) / 3.0, (q1 + 2.0 * q2) / 3.0, (q1 + 4.0 * q2 + q3) / 6.0};
}

/// The uniform cubic B-spline control points q0..q3 whose segment is this Bezier (the inverse of
/// uniform_bspline_to_bezier): q0 = 6b0 - 7b1 + 2b2, q1 = 2b1 - b2, q2 = 2b2 - b1, q3 = 2b1 - 7b2 + 6b3.
template <int D>
std::array<VecN<D>, 4> bezier_to_uniform_bspline(const CubicBezier<D>& b) noexcept {
  const auto& p = b.control_points();
  return {6.0 * p[0] - 7.0 * p[1] + 2.0 * p[2], 2.0 * p[1] - p[2], 2.0 * p[2] - p[1],
          2.0 * p[1] - 7.0 * p[2] + 6.0 * p[3]};
}

/// The uniform (alpha = 0) Catmull-Rom points p0..p3 whose middle segment is this Bezier:
/// p1 = b0, p2 = b3, p0 = b3 - 6 (b1 - b0), p3 = b0 + 6 (b3 - b2).
template <int D>
std::array<VecN<D>, 4> bezier_to_catmull_rom(const CubicBezier<D>& b) noexcept {
  const auto& p = b.control_points();
  return {p[3] - 6.0 * (p[1] - p[0]), p[0], p[3], p[0] + 6.0 * (p[3] - p[2])};
}

}  // namespace kinema::curve
