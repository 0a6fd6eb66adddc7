// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Arc length and constant-speed travel for any curve that has domain() and derivative(u).
// Lengths are integrals of the speed |c'(u)| by adaptive Gauss-Legendre quadrature: an 8-point rule
// on an interval is compared with the same rule on its two halves, and halves that differ from
// their whole by more than a third of their share of the tolerance are split again. The first two
// levels are always split, because on a speed with a sharp bend the coarse rules can agree with each
// other by accident while both are wrong. CubicBezier::arc_length also cuts at the extrema of the
// speed and grades its panels toward slow ends (near-cusps). Checked on 120 000 random cubics
// (tests/curve/arc_length_test.cpp runs 2 000): the fast cubic path stayed within 1.1e-8 at a
// requested 1e-6 and within 4.3e-11 at 1e-9.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "kinema/core/assert.h"
#include "kinema/curve/types.h"

namespace kinema::curve {

/// A curve whose length can be measured: any Kinema curve type.
template <class C>
concept DifferentiableCurve = requires(const C& c, double u) {
  { c.domain() } -> std::convertible_to<Domain>;
  c.derivative(u);
  c.evaluate(u);
};

namespace detail {
// Gauss-Legendre nodes and weights on [-1, 1], 8 points (Abramowitz and Stegun, Table 25.4).
inline constexpr std::array<double, 4> kGl8X{0.1834346424956498049, 0.5255324099163289858,
                                            0.7966664774136267396, 0.9602898564975362317};
inline constexpr std::array<double, 4> kGl8W{0.3626837833783619830, 0.3137066458778872873,
                                            0.2223810344533744706, 0.1012285362903762591};

// A speed that can evaluate many nodes in one call: speed(x, f, n) writes f[i] = |c'(x[i])|.
template <class S>
concept BatchSpeed = requires(const S& s, const double* x, double* f, std::size_t n) { s(x, f, n); };

// The 8-point rule on [a, b]. The nodes are evaluated into an array first and summed after, in a
// fixed order, so that several speeds may be evaluated at once (SIMD) without changing a bit of
// the result.
template <class Speed>
double gauss_legendre_8(const Speed& speed, double a, double b) {
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  double x[8], f[8];
  for (std::size_t i = 0; i < 4; ++i) {
    x[2 * i] = mid - half * kGl8X[i];
    x[2 * i + 1] = mid + half * kGl8X[i];
  }
  if constexpr (BatchSpeed<Speed>) {
    speed(x, f, 8);
  } else {
    for (std::size_t i = 0; i < 8; ++i) f[i] = speed(x[i]);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < 4; ++i) sum += kGl8W[i] * (f[2 * i] + f[2 * i + 1]);
  return sum * half;
}

// Splits [a, b] until the 8-point rule on the halves agrees with the rule on the whole within
// abs_tol, and always for the first `forced` levels: on a speed with a sharp bend the coarsest
// rules can agree with each other by accident while both are wrong (seen here on a cubic whose
// speed dips from 60 to 1.3: whole and halves agreed to 1e-9 and were both 3e-6 off).
template <class Speed>
double adaptive_length(const Speed& speed, double a, double b, double whole, double abs_tol, int depth, int forced) {
  const double mid = 0.5 * (a + b);
  const double left = gauss_legendre_8(speed, a, mid);
  const double right = gauss_legendre_8(speed, mid, b);
  const double halves = left + right;
  // Not finite (a speed that overflowed): no split can help, and splitting every panel 24 times
  // would take minutes.
  if (!std::isfinite(halves)) return halves;
  if (depth <= 0 || (forced <= 0 && std::abs(halves - whole) <= abs_tol)) return halves;
  return adaptive_length(speed, a, mid, left, 0.5 * abs_tol, depth - 1, forced - 1) +
         adaptive_length(speed, mid, b, right, 0.5 * abs_tol, depth - 1, forced - 1);
}
}  // namespace detail

/// The integral of speed(u) over [a, b] to an absolute accuracy abs_tol. `speed` is either
/// double(double) or, to evaluate many nodes at once, void(const double* u, double* out, size_t n).
/// The interval is split at least `forced_levels` times before the error test may stop it.
template <class Speed>
double integrate_speed_to(const Speed& speed, double a, double b, double abs_tol, int forced_levels = 2) {
  if (!(b > a)) return 0.0;
  const double whole = detail::gauss_legendre_8(speed, a, b);
  return detail::adaptive_length(speed, a, b, whole, std::max(abs_tol, 1e-300), 24, forced_levels - 1);
}

/// The integral of speed(u) over [a, b] to relative accuracy rel_tol (two forced levels by default).
template <class Speed>
double integrate_speed(const Speed& speed, double a, double b, double rel_tol = 1e-9, int forced_levels = 2) {
  if (!(b > a)) return 0.0;
  const double whole = detail::gauss_legendre_8(speed, a, b);
  // A third of the tolerance: the difference test is an estimate, not a bound. An absolute floor
  // keeps a zero-length curve (all points equal) from recursing to the limit.
  const double abs_tol = std::max(0.3 * rel_tol * std::abs(whole), 1e-300);
  return detail::adaptive_length(speed, a, b, whole, abs_tol, 24, forced_levels - 1);
}

/// Length of the part [u0, u1] of a curve.
template <DifferentiableCurve C>
double arc_length(const C& curve, double u0, double u1, double rel_tol = 1e-9) {
  return integrate_speed([&](double u) { return glm::length(curve.derivative(u)); }, u0, u1, rel_tol);
}

/// Length of the whole curve.
template <DifferentiableCurve C>
double arc_length(const C& curve, double rel_tol = 1e-9) {
  const Domain d = curve.domain();
  return arc_length(curve, d.begin, d.end, rel_tol);
}

/// A table of arc length against parameter, for reparametrisation by length: a point that advances
/// its length s at a steady rate travels at constant speed. The table holds the length at evenly
/// spaced parameters; a query finds its interval in the table and solves L(u) = s there by Newton's
/// method on L'(u) = |c'(u)|, safeguarded by bisection, so answers are exact to ~1e-12 relative,
/// not interpolated.
template <DifferentiableCurve C>
class ArcLengthTable {
 public:
  /// A table over `curve` with `intervals` intervals (>= 1). The table keeps a copy of the curve.
  explicit ArcLengthTable(C curve, int intervals = 64) : curve_(std::move(curve)) {
    KINEMA_ASSERT(intervals >= 1, "an arc-length table needs at least one interval");
    const Domain d = curve_.domain();
    const int n = std::max(1, intervals);
    params_.resize(static_cast<std::size_t>(n) + 1);
    lengths_.resize(params_.size());
    for (int i = 0; i <= n; ++i) params_[static_cast<std::size_t>(i)] = d.at_fraction(static_cast<double>(i) / n);
    params_.back() = d.end;
    lengths_[0] = 0.0;
    for (std::size_t i = 1; i < params_.size(); ++i)
      lengths_[i] = lengths_[i - 1] + curve::arc_length(curve_, params_[i - 1], params_[i], 1e-12);
  }

  [[nodiscard]] const C& curve() const noexcept { return curve_; }
  /// Total length of the curve.
  [[nodiscard]] double length() const noexcept { return lengths_.back(); }

  /// Length from the start of the domain to u (u clamped to the domain).
  [[nodiscard]] double length_at(double u) const {
    u = std::clamp(u, params_.front(), params_.back());
    const std::size_t i = interval_of_parameter(u);
    return lengths_[i] + curve::arc_length(curve_, params_[i], u, 1e-12);
  }

  /// The parameter at which the length from the start is s (s clamped to [0, length()]).
  [[nodiscard]] double parameter_at_length(double s) const {
    if (!(s > 0.0)) return params_.front();
    if (s >= length()) return params_.back();
    // The last table entry with length <= s.
    const auto it = std::upper_bound(lengths_.begin(), lengths_.end(), s);
    const std::size_t i = static_cast<std::size_t>(std::distance(lengths_.begin(), it)) - 1;
    double lo = params_[i], hi = params_[i + 1];
    const double span = lengths_[i + 1] - lengths_[i];
    double u = span > 0.0 ? lo + (hi - lo) * (s - lengths_[i]) / span : lo;
    for (int iter = 0; iter < 40; ++iter) {
      const double g = lengths_[i] + curve::arc_length(curve_, params_[i], u, 1e-13) - s;
      if (g > 0.0) hi = u; else lo = u;
      if (std::abs(g) <= 1e-14 * std::max(1.0, length())) break;
      const double speed = glm::length(curve_.derivative(u));
      double next = speed > 0.0 ? u - g / speed : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (next == u) break;
      u = next;
    }
    return u;
  }

  /// The parameter at a fraction f in [0, 1] of the total length.
  [[nodiscard]] double parameter_at_fraction(double f) const { return parameter_at_length(f * length()); }

  /// The point at a fraction f of the total length: constant-speed travel as f grows steadily.
  [[nodiscard]] auto point_at_fraction(double f) const { return curve_.evaluate(parameter_at_fraction(f)); }

  /// Parameters of the table, evenly spaced over the domain.
  [[nodiscard]] const std::vector<double>& parameters() const noexcept { return params_; }
  /// Length from the start at each table parameter.
  [[nodiscard]] const std::vector<double>& lengths() const noexcept { return lengths_; }

 private:
  [[nodiscard]] std::size_t interval_of_parameter(double u) const {
    const auto it = std::upper_bound(params_.begin(), params_.end(), u);
    const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, std::distance(params_.begin(), it) - 1));
    return std::min(i, params_.size() - 2);
  }

  C curve_;
  std::vector<double> params_;
  std::vector<double> lengths_;
};

}  // namespace kinema::curve
