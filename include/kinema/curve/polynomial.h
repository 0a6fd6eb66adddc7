// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Polynomials y = a + b x + c x^2 + d x^3 + ... of any degree, as in the lecture: coefficients are
// stored lowest power first, so {1, -2, 1} is y = 1 - 2x + x^2.
#include <span>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/curve/types.h"

namespace kinema::curve {

class Polynomial {
 public:
  Polynomial() = default;
  /// The polynomial with these coefficients, constant term first (finite numbers).
  explicit Polynomial(std::vector<double> coefficients) : c_(std::move(coefficients)) {}
  /// Checked construction: every coefficient finite.
  static Result<Polynomial> create(std::vector<double> coefficients);
  /// The polynomial of lowest degree through the points (x_i, y_i) (distinct x; Newton's divided
  /// differences, then expanded to the power basis).
  static Result<Polynomial> interpolate(std::span<const Vec2> points);
  /// The least-squares polynomial of the given degree through the points (needs degree + 1
  /// distinct x), by QR factorisation of the Vandermonde matrix.
  static Result<Polynomial> fit(std::span<const Vec2> points, int degree);

  /// Coefficients, constant term first (possibly with trailing zeros).
  [[nodiscard]] const std::vector<double>& coefficients() const noexcept { return c_; }
  /// The highest power with a non-zero coefficient; -1 for the zero polynomial.
  [[nodiscard]] int degree() const noexcept;
  /// y(x) by Horner's rule.
  [[nodiscard]] double evaluate(double x) const noexcept;
  [[nodiscard]] double operator()(double x) const noexcept { return evaluate(x); }
  /// dy/dx as a polynomial.
  [[nodiscard]] Polynomial derivative() const;
  /// Real roots, ascending, each listed once, for degree <= 3 (closed forms, polished by Newton
  /// steps). The zero polynomial and constants have none; degree > 3 is an error.
  [[nodiscard]] Result<std::vector<double>> real_roots() const;

 private:
  std::vector<double> c_;
};

/// Real roots of a0 + a1 x + a2 x^2 + a3 x^3 (leading coefficients may be zero), ascending and
/// distinct, written to roots; returns how many. The closed forms are polished by up to three
/// Newton steps each unless `polish` is false (about twice as fast; the closed forms alone are good
/// to about 1e-12 relative except near multiple roots). Allocates nothing.
int solve_cubic(double a0, double a1, double a2, double a3, std::span<double, 3> roots, bool polish = true) noexcept;

}  // namespace kinema::curve
