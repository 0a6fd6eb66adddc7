// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/bspline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "curve/validate.h"
#include "kinema/core/assert.h"
#include "kinema/core/format.h"

namespace kinema::curve {

namespace {

// Control points of the derivative of the spline (degree p, knots u): Q_i = p (P_{i+1} - P_i) /
// (u_{i+p+1} - u_{i+1}), zero where the knot interval is empty.
template <int D>
std::vector<VecN<D>> derivative_points(int p, std::span<const VecN<D>> pts, std::span<const double> u) {
  std::vector<VecN<D>> q;
  if (pts.size() < 2 || p < 1) return q;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double du = u[i + static_cast<std::size_t>(p) + 1] - u[i + 1];
    q.push_back(du > 0.0 ? (static_cast<double>(p) / du) * (pts[i + 1] - pts[i]) : VecN<D>(0.0));
  }
  return q;
}

// de Boor's algorithm on span k of a spline of degree p (knots u, points P): the point at x.
template <int D>
VecN<D> de_boor(int p, std::span<const VecN<D>> pts, std::span<const double> u, std::size_t k, double x) {
  if (p == 0) return pts[k];
  std::array<VecN<D>, 16> small;
  std::vector<VecN<D>> big;
  VecN<D>* d = small.data();
  if (p + 1 > 16) {
    big.resize(static_cast<std::size_t>(p) + 1);
    d = big.data();
  }
  const auto ps = static_cast<std::size_t>(p);
  for (std::size_t j = 0; j <= ps; ++j) d[j] = pts[j + k - ps];
  for (std::size_t r = 1; r <= ps; ++r)
    for (std::size_t j = ps; j >= r; --j) {
      const double lo = u[j + k - ps], hi = u[j + 1 + k - r];
      const double a = hi > lo ? (x - lo) / (hi - lo) : 0.0;
      d[j] = (1.0 - a) * d[j - 1] + a * d[j];
    }
  return d[ps];
}

// The span of x for degree p over n points: p <= k <= n - 1.
std::size_t span_of(int p, std::size_t n, std::span<const double> u, double x) {
  const auto ps = static_cast<std::size_t>(p);
  if (x >= u[n]) {
    std::size_t k = n - 1;
    while (k > ps && u[k] >= u[n]) --k;  // last non-empty span
    return k;
  }
  if (x <= u[ps]) {
    std::size_t k = ps;
    while (k + 1 < n && u[k + 1] <= u[ps]) ++k;
    return k;
  }
  const auto it = std::upper_bound(u.begin() + static_cast<std::ptrdiff_t>(ps), u.begin() + static_cast<std::ptrdiff_t>(n) + 1, x);
  return static_cast<std::size_t>(std::distance(u.begin(), it)) - 1;
}

}  // namespace

template <int D>
Result<BSpline<D>> BSpline<D>::create(int degree, std::vector<Vec> points, std::vector<double> knots) {
  if (degree < 1) return fail("the degree must be 1 or more, got " + std::to_string(degree));
  if (auto s = detail::check_count(points.size(), static_cast<std::size_t>(degree) + 1, "control points",
                                   ("a B-spline of degree " + std::to_string(degree)).c_str());
      !s)
    return tl::unexpected(s.error());
  if (auto s = detail::check_finite<D>(points, "control point"); !s) return tl::unexpected(s.error());
  const std::size_t n = points.size();
  const std::size_t m = n + static_cast<std::size_t>(degree) + 1;
  if (knots.size() != m)
    return fail("a B-spline of degree " + std::to_string(degree) + " with " + std::to_string(n) +
                " control points needs " + std::to_string(m) + " knots (points + degree + 1), got " +
                std::to_string(knots.size()));
  for (std::size_t i = 0; i < m; ++i) {
    if (!std::isfinite(knots[i])) return fail("knot " + std::to_string(i) + " is not a finite number");
    if (i > 0 && knots[i] < knots[i - 1])
      return fail("knots must not decrease: knot " + std::to_string(i) + " (" + to_text(knots[i]) +
                  ") is less than knot " + std::to_string(i - 1) + " (" + to_text(knots[i - 1]) + ")");
  }
  for (std::size_t i = 0; i < m;) {
    std::size_t j = i;
    while (j < m && knots[j] == knots[i]) ++j;
    if (j - i > static_cast<std::size_t>(degree) + 1)
      return fail("knot " + to_text(knots[i]) + " is repeated " + std::to_string(j - i) +
                  " times; at most degree + 1 = " + std::to_string(degree + 1) + " are allowed");
    i = j;
  }
  if (!(knots[static_cast<std::size_t>(degree)] < knots[n]))
    return fail("the knot domain [k_" + std::to_string(degree) + ", k_" + std::to_string(n) + "] is empty");
  BSpline b;
  b.degree_ = degree;
  b.points_ = std::move(points);
  b.knots_ = std::move(knots);
  b.d1_ = derivative_points<D>(degree, b.points_, b.knots_);
  if (degree >= 2)
    b.d2_ = derivative_points<D>(degree - 1, b.d1_, std::span<const double>(b.knots_).subspan(1, m - 2));
  b.pieces_ = b.to_bezier_spline();
  return b;
}

template <int D>
Result<BSpline<D>> BSpline<D>::uniform(int degree, std::vector<Vec> points) {
  std::vector<double> k(points.size() + static_cast<std::size_t>(std::max(degree, 0)) + 1);
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<double>(i);
  return create(degree, std::move(points), std::move(k));
}

template <int D>
Result<BSpline<D>> BSpline<D>::clamped(int degree, std::vector<Vec> points) {
  const std::size_t n = points.size();
  const auto p = static_cast<std::size_t>(std::max(degree, 0));
  std::vector<double> k(n + p + 1);
  for (std::size_t i = 0; i < k.size(); ++i) {
    const auto ii = static_cast<double>(i), pp = static_cast<double>(p);
    k[i] = std::clamp(ii - pp, 0.0, static_cast<double>(n) - pp);
  }
  return create(degree, std::move(points), std::move(k));
}

template <int D>
Domain BSpline<D>::domain() const noexcept {
  return {knots_[static_cast<std::size_t>(degree_)], knots_[points_.size()]};
}

template <int D>
std::size_t BSpline<D>::find_span(double u) const noexcept {
  return span_of(degree_, points_.size(), knots_, u);
}

template <int D>
typename BSpline<D>::Vec BSpline<D>::evaluate(double u) const noexcept {
  return de_boor<D>(degree_, points_, knots_, find_span(u), u);
}

template <int D>
typename BSpline<D>::Vec BSpline<D>::derivative(double u) const noexcept {
  const std::size_t k = find_span(u);
  // The derivative spline has degree p - 1 over knots u_1.., so span k maps to k - 1.
  return de_boor<D>(degree_ - 1, d1_, std::span<const double>(knots_).subspan(1), k - 1, u);
}

template <int D>
typename BSpline<D>::Vec BSpline<D>::second_derivative(double u) const noexcept {
  if (degree_ < 2) return Vec(0.0);
  const std::size_t k = find_span(u);
  return de_boor<D>(degree_ - 2, d2_, std::span<const double>(knots_).subspan(2), k - 2, u);
}

template <int D>
void BSpline<D>::evaluate(std::span<const double> u, std::span<Vec> out) const noexcept {
  KINEMA_ASSERT(out.size() >= u.size(), "BSpline::evaluate needs one output per parameter");
  pieces_.evaluate(u, out);
}

template <int D>
void BSpline<D>::basis(double u, std::span<double> weights) const noexcept {
  KINEMA_ASSERT(weights.size() == points_.size(), "BSpline::basis needs one weight per control point");
  std::fill(weights.begin(), weights.end(), 0.0);
  const auto p = static_cast<std::size_t>(degree_);
  const std::size_t k = find_span(u);
  // The NURBS Book, algorithm A2.2: the p + 1 non-zero functions N_{k-p..k, p}(u).
  std::vector<double> n(p + 1), left(p + 1), right(p + 1);
  n[0] = 1.0;
  for (std::size_t j = 1; j <= p; ++j) {
    left[j] = u - knots_[k + 1 - j];
    right[j] = knots_[k + j] - u;
    double saved = 0.0;
    for (std::size_t r = 0; r < j; ++r) {
      const double denom = right[r + 1] + left[j - r];
      const double temp = denom != 0.0 ? n[r] / denom : 0.0;
      n[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n[j] = saved;
  }
  for (std::size_t j = 0; j <= p; ++j) weights[k - p + j] = n[j];
}

template <int D>
Result<BSpline<D>> BSpline<D>::insert_knot(double u) const {
  const Domain d = domain();
  if (!(u >= d.begin && u <= d.end))
    return fail("a knot can be inserted only inside the domain [" + to_text(d.begin) + ", " +
                to_text(d.end) + "], got " + to_text(u));
  const auto p = static_cast<std::size_t>(degree_);
  const std::size_t k = find_span(u);
  // Boehm: Q_i = (1 - a_i) P_{i-1} + a_i P_i for k - p < i <= k, a_i = (u - u_i) / (u_{i+p} - u_i).
  std::vector<Vec> q;
  q.reserve(points_.size() + 1);
  for (std::size_t i = 0; i <= points_.size(); ++i) {
    if (i + p <= k) {
      q.push_back(points_[i]);
    } else if (i > k) {
      q.push_back(points_[i - 1]);
    } else {
      const double denom = knots_[i + p] - knots_[i];
      const double a = denom > 0.0 ? (u - knots_[i]) / denom : 0.0;
      q.push_back((1.0 - a) * points_[i - 1] + a * points_[i]);
    }
  }
  std::vector<double> kn = knots_;
  kn.insert(kn.begin() + static_cast<std::ptrdiff_t>(k) + 1, u);
  return create(degree_, std::move(q), std::move(kn));
}

template <int D>
BezierSpline<D> BSpline<D>::to_bezier_spline() const {
  const auto p = static_cast<std::size_t>(degree_);
  const Domain dom = domain();
  // Distinct knots inside the domain, with their multiplicity in the original vector.
  std::vector<double> breaks;
  Continuity claimed = Continuity::kC2;
  for (std::size_t i = p; i <= points_.size(); ++i) {
    if (!breaks.empty() && knots_[i] == breaks.back()) continue;
    breaks.push_back(knots_[i]);
    if (knots_[i] > dom.begin && knots_[i] < dom.end) {
      const auto mult = static_cast<int>(std::count(knots_.begin(), knots_.end(), knots_[i]));
      const int order = std::min(2, degree_ - mult);
      if (order < static_cast<int>(claimed)) claimed = static_cast<Continuity>(order);
    }
  }
  // The Bezier control points of the polynomial piece on [a, b] are its blossom values
  // f(a, ..., a, b, ..., b) (p - j copies of a, j of b); de Boor's algorithm evaluates the blossom
  // when each level r uses its own argument x_r.
  std::vector<BezierCurve<D>> segs;
  for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
    const double a = breaks[s], b = breaks[s + 1];
    const std::size_t k = find_span(0.5 * (a + b));
    std::vector<Vec> ctrl;
    for (std::size_t j = 0; j <= p; ++j) {
      // Blossom arguments: p - j copies of a, then j copies of b.
      std::vector<Vec> d(p + 1);
      for (std::size_t i = 0; i <= p; ++i) d[i] = points_[i + k - p];
      for (std::size_t r = 1; r <= p; ++r) {
        const double x = r <= p - j ? a : b;
        for (std::size_t i = p; i >= r; --i) {
          const double lo = knots_[i + k - p], hi = knots_[i + 1 + k - r];
          const double t = hi > lo ? (x - lo) / (hi - lo) : 0.0;
          d[i] = (1.0 - t) * d[i - 1] + t * d[i];
        }
      }
      ctrl.push_back(d[p]);
    }
    segs.push_back(*BezierCurve<D>::create(std::move(ctrl)));
  }
  auto spline = BezierSpline<D>::create(std::move(segs), std::move(breaks), claimed);
  KINEMA_ASSERT(spline.has_value(), "a valid B-spline has increasing distinct knots");
  return *spline;
}

template class BSpline<1>;
template class BSpline<2>;
template class BSpline<3>;

}  // namespace kinema::curve
