// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// B-splines of any degree p over a knot vector u_0 <= u_1 <= ... <= u_{n+p} (n control points),
// evaluated by de Boor's algorithm; basis functions by the Cox-de Boor recurrence (Piegl and Tiller,
// The NURBS Book, A2.2); knot insertion by Boehm's algorithm. The curve is defined on the knot
// domain [u_p, u_n]. "Uniform" knots are 0, 1, ..., n + p (the domain is [p, n]); "clamped" knots
// repeat the ends p + 1 times so that the curve starts and ends at its first and last points.
#include <span>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/curve/spline.h"

namespace kinema::curve {

template <int D>
class BSpline {
 public:
  using Vec = VecN<D>;

  /// The B-spline of degree p >= 1 with n >= p + 1 control points and n + p + 1 knots that never
  /// decrease, with u_p < u_n, and no knot repeated more than p + 1 times.
  static Result<BSpline> create(int degree, std::vector<Vec> points, std::vector<double> knots);
  /// Uniform knots 0, 1, ..., n + p (the uniform cubic B-spline for p = 3).
  static Result<BSpline> uniform(int degree, std::vector<Vec> points);
  /// Clamped (open) uniform knots: p + 1 zeros, 1, 2, ..., then p + 1 copies of n - p.
  static Result<BSpline> clamped(int degree, std::vector<Vec> points);

  [[nodiscard]] int degree() const noexcept { return degree_; }
  [[nodiscard]] const std::vector<Vec>& control_points() const noexcept { return points_; }
  [[nodiscard]] const std::vector<double>& knots() const noexcept { return knots_; }
  /// [u_p, u_n].
  [[nodiscard]] Domain domain() const noexcept;

  /// The knot span k (p <= k <= n - 1) with u_k <= u < u_{k+1}; u at or past the end of the domain
  /// gives the last non-empty span.
  [[nodiscard]] std::size_t find_span(double u) const noexcept;
  [[nodiscard]] Vec evaluate(double u) const noexcept;
  [[nodiscard]] Vec derivative(double u) const noexcept;
  [[nodiscard]] Vec second_derivative(double u) const noexcept;
  /// out[i] = c(u[i]), through the polynomial pieces (power form for cubics) built once at
  /// creation: the same curve as de Boor's algorithm, to rounding, at a fraction of the cost.
  void evaluate(std::span<const double> u, std::span<Vec> out) const noexcept;

  /// Every basis function N_{i,p}(u), i = 0 .. n - 1 (weights.size() == n); they sum to 1 on the domain.
  void basis(double u, std::span<double> weights) const noexcept;
  /// The curve with the knot u inserted once (same shape, one more control point).
  [[nodiscard]] Result<BSpline> insert_knot(double u) const;
  /// The same curve as a piecewise Bezier spline of degree p over the distinct knots of the domain,
  /// claiming C^(p - m) at each interior knot of multiplicity m (capped at C2).
  [[nodiscard]] BezierSpline<D> to_bezier_spline() const;

  BSpline() = default;

 private:
  int degree_ = 3;
  std::vector<Vec> points_;
  std::vector<double> knots_;
  std::vector<Vec> d1_;  // control points of the derivative spline (knots u_1 .. u_{m-1})
  std::vector<Vec> d2_;  // control points of the second derivative (knots u_2 .. u_{m-2})
  BezierSpline<D> pieces_;  // the same curve as Bezier pieces over the distinct knots
};

}  // namespace kinema::curve
