// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Bezier curves. BezierCurve<D> has any degree n >= 1 (n + 1 control points) and evaluates by de
// Casteljau's algorithm (stable for every degree) or in Bernstein form, as the lecture writes it:
//   c(u) = sum_i p_i B_i^n(u),  B_i^n(u) = C(n, i) u^i (1 - u)^(n - i),  u in [0, 1].
// CubicBezier<D> is the fast cubic case, kept in power form for Horner evaluation and batches.
#include <array>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/curve/types.h"

namespace kinema::curve {

/// The Bernstein basis polynomial B_i^n(u) = C(n, i) u^i (1 - u)^(n - i), for 0 <= i <= n.
double bernstein(int n, int i, double u) noexcept;

/// All n + 1 Bernstein polynomials of degree n at u, written to out (out.size() == n + 1).
void bernstein_all(int n, double u, std::span<double> out) noexcept;

/// A Bezier curve of any degree over u in [0, 1].
template <int D>
class BezierCurve {
 public:
  using Vec = VecN<D>;

  /// The curve with these control points (at least two, all finite).
  static Result<BezierCurve> create(std::vector<Vec> control_points);

  [[nodiscard]] int degree() const noexcept { return static_cast<int>(points_.size()) - 1; }
  [[nodiscard]] const std::vector<Vec>& control_points() const noexcept { return points_; }
  [[nodiscard]] Domain domain() const noexcept { return {0.0, 1.0}; }

  /// The point at u by de Casteljau's algorithm (any u; u outside [0, 1] extrapolates).
  [[nodiscard]] Vec evaluate(double u) const noexcept;
  /// The point at u as the Bernstein sum of the lecture; equal to evaluate() up to rounding.
  [[nodiscard]] Vec evaluate_bernstein(double u) const noexcept;
  /// dc/du at u.
  [[nodiscard]] Vec derivative(double u) const noexcept;
  /// d2c/du2 at u.
  [[nodiscard]] Vec second_derivative(double u) const noexcept;

  /// The hodograph: the degree n - 1 curve n (p_{i+1} - p_i), which is dc/du (a constant for n = 1).
  [[nodiscard]] BezierCurve derivative_curve() const;
  /// The two halves [0, u] and [u, 1], each reparametrised to [0, 1] (0 < u < 1).
  [[nodiscard]] std::pair<BezierCurve, BezierCurve> split(double u) const;
  /// The same curve with one more control point (degree n + 1).
  [[nodiscard]] BezierCurve elevate() const;
  /// The smallest axis-aligned box around the curve (not the control polygon).
  [[nodiscard]] Box<D> bounding_box() const;
  /// The point of the curve nearest to p.
  [[nodiscard]] ClosestPoint<D> closest_point(const Vec& p) const;
  /// Length of the curve, to relative accuracy rel_tol (adaptive Gauss-Legendre).
  [[nodiscard]] double arc_length(double rel_tol = 1e-9) const;
  /// Length of the part [u0, u1].
  [[nodiscard]] double arc_length(double u0, double u1, double rel_tol = 1e-9) const;

  BezierCurve() = default;

 private:
  explicit BezierCurve(std::vector<Vec> p) : points_(std::move(p)) {}
  std::vector<Vec> points_;
};

/// A cubic Bezier curve, c(u) = a + b u + c u^2 + d u^3 after conversion from its control points.
template <int D>
class CubicBezier {
 public:
  using Vec = VecN<D>;

  CubicBezier() = default;
  CubicBezier(const Vec& p0, const Vec& p1, const Vec& p2, const Vec& p3) noexcept;
  explicit CubicBezier(const std::array<Vec, 4>& p) noexcept : CubicBezier(p[0], p[1], p[2], p[3]) {}

  [[nodiscard]] const std::array<Vec, 4>& control_points() const noexcept { return p_; }
  /// Power-basis coefficients {a, b, c, d} of c(u) = a + b u + c u^2 + d u^3.
  [[nodiscard]] const std::array<Vec, 4>& power_coefficients() const noexcept { return k_; }
  [[nodiscard]] Domain domain() const noexcept { return {0.0, 1.0}; }

  [[nodiscard]] Vec evaluate(double u) const noexcept { return k_[0] + u * (k_[1] + u * (k_[2] + u * k_[3])); }
  [[nodiscard]] Vec derivative(double u) const noexcept { return k_[1] + u * (2.0 * k_[2] + u * (3.0 * k_[3])); }
  [[nodiscard]] Vec second_derivative(double u) const noexcept { return 2.0 * k_[2] + u * (6.0 * k_[3]); }

  /// Evaluates at every parameter in u, writing out[i] = c(u[i]) (out.size() >= u.size()).
  void evaluate(std::span<const double> u, std::span<Vec> out) const noexcept;
  /// Evaluates at n parameters spaced evenly over [0, 1], both ends included (n >= 2).
  void sample_uniform(std::span<Vec> out) const noexcept;

  /// Length to relative accuracy rel_tol (adaptive Gauss-Legendre over |c'(u)|).
  [[nodiscard]] double arc_length(double rel_tol = 1e-9) const noexcept;
  [[nodiscard]] BezierCurve<D> to_bezier() const;

 private:
  std::array<Vec, 4> p_{};
  std::array<Vec, 4> k_{};
};

}  // namespace kinema::curve
