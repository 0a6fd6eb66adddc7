// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/polynomial.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace kinema::curve {

Result<Polynomial> Polynomial::create(std::vector<double> coefficients) {
  for (std::size_t i = 0; i < coefficients.size(); ++i)
    if (!std::isfinite(coefficients[i]))
      return fail("coefficient " + std::to_string(i) + " is not a finite number");
  return Polynomial(std::move(coefficients));
}

namespace {
Status check_points(std::span<const Vec2> points, std::size_t need) {
  if (points.size() < need)
    return fail("needs at least " + std::to_string(need) + " points, got " + std::to_string(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y))
      return fail("point " + std::to_string(i) + " has a coordinate that is not a finite number");
    for (std::size_t j = 0; j < i; ++j)
      if (points[j].x == points[i].x)
        return fail("points " + std::to_string(j) + " and " + std::to_string(i) + " have the same x; a polynomial y(x) needs distinct x");
  }
  return {};
}
}  // namespace

Result<Polynomial> Polynomial::interpolate(std::span<const Vec2> points) {
  if (auto s = check_points(points, 1); !s) return tl::unexpected(s.error());
  const std::size_t n = points.size();
  // Divided differences in place: dd[i] = f[x_0, ..., x_i].
  std::vector<double> dd(n);
  for (std::size_t i = 0; i < n; ++i) dd[i] = points[i].y;
  for (std::size_t j = 1; j < n; ++j)
    for (std::size_t i = n - 1; i >= j; --i) dd[i] = (dd[i] - dd[i - 1]) / (points[i].x - points[i - j].x);
  // Expand the Newton form from the innermost term: p = dd[n-1]; p = p (x - x_i) + dd[i].
  std::vector<double> c(n, 0.0);
  c[0] = dd[n - 1];
  for (std::size_t step = 1; step < n; ++step) {
    const std::size_t i = n - 1 - step;
    const double xi = points[i].x;
    // c <- c * (x - xi) + dd[i]
    for (std::size_t k = step; k >= 1; --k) c[k] = c[k - 1] - xi * c[k];
    c[0] = -xi * c[0] + dd[i];
  }
  return Polynomial(std::move(c));
}

Result<Polynomial> Polynomial::fit(std::span<const Vec2> points, int degree) {
  if (degree < 0) return fail("the degree must be 0 or more, got " + std::to_string(degree));
  const auto cols = static_cast<std::size_t>(degree) + 1;
  if (auto s = check_points(points, cols); !s) return tl::unexpected(s.error());
  const std::size_t rows = points.size();
  // Householder QR of the Vandermonde matrix A (rows x cols), applied to y as it goes.
  std::vector<double> a(rows * cols), y(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    double p = 1.0;
    for (std::size_t k = 0; k < cols; ++k, p *= points[r].x) a[r * cols + k] = p;
    y[r] = points[r].y;
  }
  for (std::size_t k = 0; k < cols; ++k) {
    double norm = 0.0;
    for (std::size_t r = k; r < rows; ++r) norm += a[r * cols + k] * a[r * cols + k];
    norm = std::sqrt(norm);
    if (norm == 0.0) return fail("the points do not determine a polynomial of degree " + std::to_string(degree));
    const double alpha = a[k * cols + k] > 0.0 ? -norm : norm;
    std::vector<double> v(rows - k);
    for (std::size_t r = k; r < rows; ++r) v[r - k] = a[r * cols + k];
    v[0] -= alpha;
    double vv = 0.0;
    for (double e : v) vv += e * e;
    if (vv == 0.0) continue;
    for (std::size_t j = k; j < cols; ++j) {
      double s = 0.0;
      for (std::size_t r = k; r < rows; ++r) s += v[r - k] * a[r * cols + j];
      s = 2.0 * s / vv;
      for (std::size_t r = k; r < rows; ++r) a[r * cols + j] -= s * v[r - k];
    }
    double s = 0.0;
    for (std::size_t r = k; r < rows; ++r) s += v[r - k] * y[r];
    s = 2.0 * s / vv;
    for (std::size_t r = k; r < rows; ++r) y[r] -= s * v[r - k];
  }
  std::vector<double> c(cols);
  for (std::size_t k = cols; k-- > 0;) {
    double s = y[k];
    for (std::size_t j = k + 1; j < cols; ++j) s -= a[k * cols + j] * c[j];
    c[k] = s / a[k * cols + k];
  }
  return Polynomial(std::move(c));
}

int Polynomial::degree() const noexcept {
  for (std::size_t i = c_.size(); i-- > 0;)
    if (c_[i] != 0.0) return static_cast<int>(i);
  return -1;
}

double Polynomial::evaluate(double x) const noexcept {
  double y = 0.0;
  for (std::size_t i = c_.size(); i-- > 0;) y = y * x + c_[i];
  return y;
}

Polynomial Polynomial::derivative() const {
  if (c_.size() <= 1) return Polynomial({0.0});
  std::vector<double> d(c_.size() - 1);
  for (std::size_t i = 1; i < c_.size(); ++i) d[i - 1] = static_cast<double>(i) * c_[i];
  return Polynomial(std::move(d));
}

int solve_cubic(double a0, double a1, double a2, double a3, std::span<double, 3> roots, bool polish) noexcept {
  double r[3];
  int n = 0;
  if (a3 == 0.0 && a2 == 0.0) {
    if (a1 != 0.0) r[n++] = -a0 / a1;
  } else if (a3 == 0.0) {
    // The stable form: the root of larger magnitude first, then c / q, with no cancellation.
    const double disc = a1 * a1 - 4.0 * a2 * a0;
    const double scale = std::max(a1 * a1, std::abs(4.0 * a2 * a0));
    if (std::abs(disc) <= 1e-14 * scale) {
      r[n++] = -a1 / (2.0 * a2);
    } else if (disc > 0.0) {
      const double q = -0.5 * (a1 + std::copysign(std::sqrt(disc), a1));
      r[n++] = q / a2;
      if (q != 0.0) r[n++] = a0 / q;
    }
  } else {
    // x^3 + A x^2 + B x + C = 0, depressed by x = t - A/3 to t^3 + p t + q = 0.
    const double A = a2 / a3, B = a1 / a3, C = a0 / a3;
    const double p = B - A * A / 3.0;
    const double q = 2.0 * A * A * A / 27.0 - A * B / 3.0 + C;
    const double shift = -A / 3.0;
    const double disc = q * q / 4.0 + p * p * p / 27.0;
    const double scale = std::max(q * q / 4.0, std::abs(p * p * p / 27.0));
    if (scale == 0.0) {
      r[n++] = shift;  // a triple root
    } else if (std::abs(disc) <= 1e-12 * scale) {
      // A double root and a simple one.
      r[n++] = 3.0 * q / p + shift;
      r[n++] = -1.5 * q / p + shift;
    } else if (disc > 0.0) {
      const double sq = std::sqrt(disc);
      r[n++] = std::cbrt(-q / 2.0 + sq) + std::cbrt(-q / 2.0 - sq) + shift;
    } else {
      // Three real roots: the trigonometric form (no complex arithmetic).
      const double m = 2.0 * std::sqrt(-p / 3.0);
      const double theta = std::acos(std::clamp(3.0 * q / (p * m), -1.0, 1.0)) / 3.0;
      for (int k = 0; k < 3; ++k) r[n++] = m * std::cos(theta - 2.0 * std::numbers::pi * k / 3.0) + shift;
    }
  }
  // Newton polishing on the original coefficients, kept only where it does not make things worse.
  auto f = [&](double x) { return a0 + x * (a1 + x * (a2 + x * a3)); };
  auto df = [&](double x) { return a1 + x * (2.0 * a2 + x * 3.0 * a3); };
  for (int i = 0; polish && i < n; ++i) {
    double& x = r[i];
    for (int it = 0; it < 3; ++it) {
      const double fx = f(x), d = df(x);
      if (d == 0.0) break;
      const double next = x - fx / d;
      if (!(std::abs(f(next)) < std::abs(fx))) break;
      x = next;
    }
  }
  std::sort(r, r + n);
  int distinct = 0;
  for (int i = 0; i < n; ++i)
    if (distinct == 0 || std::abs(r[i] - roots[static_cast<std::size_t>(distinct) - 1]) > 1e-9 * std::max(1.0, std::abs(r[i])))
      roots[static_cast<std::size_t>(distinct++)] = r[i];
  return distinct;
}

Result<std::vector<double>> Polynomial::real_roots() const {
  const int n = degree();
  if (n > 3)
    return fail("real roots are available up to cubics; this polynomial has degree " + std::to_string(n));
  if (n <= 0) return std::vector<double>{};
  auto c = [&](std::size_t i) { return i < c_.size() ? c_[i] : 0.0; };
  std::array<double, 3> roots{};
  const int count = solve_cubic(c(0), c(1), c(2), c(3), roots);
  return std::vector<double>(roots.begin(), roots.begin() + count);
}

}  // namespace kinema::curve
