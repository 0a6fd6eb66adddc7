// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/bezier.h"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__wasm_simd128__)
#include <wasm_simd128.h>
#endif

#include "curve/bernstein_roots.h"
#include "curve/validate.h"
#include "kinema/core/assert.h"
#include "kinema/curve/arc_length.h"
#include "kinema/curve/polynomial.h"

namespace kinema::curve {

double bernstein(int n, int i, double u) noexcept {
  if (i < 0 || i > n) return 0.0;
  // C(n, i) by the multiplicative formula, exact in double for every degree used in practice.
  double binom = 1.0;
  for (int k = 1; k <= i; ++k) binom = binom * (n - i + k) / k;
  return binom * std::pow(u, i) * std::pow(1.0 - u, n - i);
}

void bernstein_all(int n, double u, std::span<double> out) noexcept {
  KINEMA_ASSERT(out.size() == static_cast<std::size_t>(n) + 1, "bernstein_all needs n + 1 outputs");
  // The triangle B_i^r = (1 - u) B_i^{r-1} + u B_{i-1}^{r-1}: no powers, no binomials.
  out[0] = 1.0;
  const double v = 1.0 - u;
  for (int r = 1; r <= n; ++r) {
    double saved = 0.0;
    for (int i = 0; i < r; ++i) {
      const double t = out[static_cast<std::size_t>(i)];
      out[static_cast<std::size_t>(i)] = saved + v * t;
      saved = u * t;
    }
    out[static_cast<std::size_t>(r)] = saved;
  }
}

template <int D>
Result<BezierCurve<D>> BezierCurve<D>::create(std::vector<Vec> control_points) {
  if (auto s = detail::check_count(control_points.size(), 2, "control points", "a Bezier curve"); !s)
    return tl::unexpected(s.error());
  if (auto s = detail::check_finite<D>(control_points, "control point"); !s) return tl::unexpected(s.error());
  return BezierCurve(std::move(control_points));
}

namespace {
// de Casteljau over a scratch buffer: on the stack for degree < 16, on the heap above.
template <int D, class Fn>
auto with_scratch(std::size_t n, Fn&& fn) {
  if (n <= 16) {
    std::array<VecN<D>, 16> buf;
    return fn(std::span<VecN<D>>(buf.data(), n));
  }
  std::vector<VecN<D>> buf(n);
  return fn(std::span<VecN<D>>(buf));
}

template <int D>
VecN<D> de_casteljau(std::span<const VecN<D>> p, double u) {
  return with_scratch<D>(p.size(), [&](std::span<VecN<D>> t) {
    std::copy(p.begin(), p.end(), t.begin());
    const double v = 1.0 - u;
    for (std::size_t r = 1; r < t.size(); ++r)
      for (std::size_t i = 0; i + r < t.size(); ++i) t[i] = v * t[i] + u * t[i + 1];
    return t[0];
  });
}

// Forward differences of order `order` scaled to derivatives: the control points of d^k c / du^k.
template <int D>
VecN<D> derivative_at(std::span<const VecN<D>> p, int order, double u) {
  const int n = static_cast<int>(p.size()) - 1;
  if (order > n) return VecN<D>(0.0);
  return with_scratch<D>(p.size(), [&](std::span<VecN<D>> t) {
    std::copy(p.begin(), p.end(), t.begin());
    double scale = 1.0;
    for (int k = 0; k < order; ++k) {
      for (int i = 0; i + k < n; ++i) t[static_cast<std::size_t>(i)] = t[static_cast<std::size_t>(i) + 1] - t[static_cast<std::size_t>(i)];
      scale *= n - k;
    }
    return scale * de_casteljau<D>(std::span<const VecN<D>>(t.data(), static_cast<std::size_t>(n - order) + 1), u);
  });
}
}  // namespace

template <int D>
typename BezierCurve<D>::Vec BezierCurve<D>::evaluate(double u) const noexcept {
  return de_casteljau<D>(points_, u);
}

template <int D>
typename BezierCurve<D>::Vec BezierCurve<D>::evaluate_bernstein(double u) const noexcept {
  Vec sum(0.0);
  const int n = degree();
  for (int i = 0; i <= n; ++i) sum += bernstein(n, i, u) * points_[static_cast<std::size_t>(i)];
  return sum;
}

template <int D>
typename BezierCurve<D>::Vec BezierCurve<D>::derivative(double u) const noexcept {
  return derivative_at<D>(points_, 1, u);
}

template <int D>
typename BezierCurve<D>::Vec BezierCurve<D>::second_derivative(double u) const noexcept {
  return derivative_at<D>(points_, 2, u);
}

template <int D>
BezierCurve<D> BezierCurve<D>::derivative_curve() const {
  const int n = degree();
  std::vector<Vec> q;
  if (n == 1) {
    // A line's derivative is a constant: keep two equal points so the result is still a curve.
    q.assign(2, points_[1] - points_[0]);
  } else {
    for (int i = 0; i < n; ++i)
      q.push_back(static_cast<double>(n) * (points_[static_cast<std::size_t>(i) + 1] - points_[static_cast<std::size_t>(i)]));
  }
  return BezierCurve(std::move(q));
}

template <int D>
std::pair<BezierCurve<D>, BezierCurve<D>> BezierCurve<D>::split(double u) const {
  std::vector<Vec> t = points_;
  const std::size_t n = t.size();
  std::vector<Vec> left(n), right(n);
  left[0] = t[0];
  right[n - 1] = t[n - 1];
  for (std::size_t r = 1; r < n; ++r) {
    for (std::size_t i = 0; i + r < n; ++i) t[i] = (1.0 - u) * t[i] + u * t[i + 1];
    left[r] = t[0];
    right[n - 1 - r] = t[n - 1 - r];
  }
  return {BezierCurve(std::move(left)), BezierCurve(std::move(right))};
}

template <int D>
BezierCurve<D> BezierCurve<D>::elevate() const {
  const std::size_t n = points_.size();  // degree + 1
  std::vector<Vec> q(n + 1);
  q[0] = points_[0];
  q[n] = points_[n - 1];
  for (std::size_t i = 1; i < n; ++i) {
    const double a = static_cast<double>(i) / static_cast<double>(n);
    q[i] = a * points_[i - 1] + (1.0 - a) * points_[i];
  }
  return BezierCurve(std::move(q));
}

template <int D>
Box<D> BezierCurve<D>::bounding_box() const {
  Box<D> box{glm::min(points_.front(), points_.back()), glm::max(points_.front(), points_.back())};
  const int n = degree();
  if (n < 2) return box;
  for (int k = 0; k < D; ++k) {
    // Extrema on axis k are the roots of the k-th coordinate of the hodograph.
    std::vector<double> h(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      h[static_cast<std::size_t>(i)] = points_[static_cast<std::size_t>(i) + 1][k] - points_[static_cast<std::size_t>(i)][k];
    for (double u : detail::bernstein_roots(h)) {
      const Vec p = evaluate(u);
      box.min = glm::min(box.min, p);
      box.max = glm::max(box.max, p);
    }
  }
  return box;
}

template <int D>
ClosestPoint<D> BezierCurve<D>::closest_point(const Vec& p) const {
  // The closest point is an end point or a root of f(u) = (c(u) - p) . c'(u). Sample f densely
  // enough to separate its roots (it has degree 2n - 1), then refine each sign change by Newton's
  // method safeguarded by bisection.
  const int samples = std::max(16, 8 * degree());
  ClosestPoint<D> best{0.0, points_.front(), glm::length(points_.front() - p)};
  auto consider = [&](double u) {
    const Vec c = evaluate(u);
    const double d = glm::length(c - p);
    if (d < best.distance) best = {u, c, d};
  };
  consider(1.0);
  auto f = [&](double u) { return glm::dot(evaluate(u) - p, derivative(u)); };
  double u0 = 0.0, f0 = f(0.0);
  for (int s = 1; s <= samples; ++s) {
    const double u1 = static_cast<double>(s) / samples;
    const double f1 = f(u1);
    if (f0 < 0.0 && f1 >= 0.0) {  // distance stops decreasing: a local minimum inside
      double lo = u0, hi = u1, u = 0.5 * (lo + hi);
      for (int it = 0; it < 60; ++it) {
        const double fu = f(u);
        if (fu < 0.0) lo = u; else hi = u;
        const Vec d1 = derivative(u);
        const double df = glm::dot(d1, d1) + glm::dot(evaluate(u) - p, second_derivative(u));
        double next = df > 0.0 ? u - fu / df : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - u) < 1e-15) { u = next; break; }
        u = next;
      }
      consider(u);
    }
    u0 = u1;
    f0 = f1;
  }
  return best;
}

template <int D>
double BezierCurve<D>::arc_length(double rel_tol) const {
  return curve::arc_length(*this, 0.0, 1.0, rel_tol);
}

template <int D>
double BezierCurve<D>::arc_length(double u0, double u1, double rel_tol) const {
  return curve::arc_length(*this, u0, u1, rel_tol);
}

template <int D>
CubicBezier<D>::CubicBezier(const Vec& p0, const Vec& p1, const Vec& p2, const Vec& p3) noexcept
    : p_{p0, p1, p2, p3} {
  k_[0] = p0;
  k_[1] = 3.0 * (p1 - p0);
  k_[2] = 3.0 * (p2 - 2.0 * p1 + p0);
  k_[3] = p3 - p0 + 3.0 * (p1 - p2);
}

template <int D>
void CubicBezier<D>::evaluate(std::span<const double> u, std::span<Vec> out) const noexcept {
  KINEMA_ASSERT(out.size() >= u.size(), "CubicBezier::evaluate needs one output per parameter");
  // Point by point: natively the D coordinates of a point go through one SIMD Horner chain; in wasm
  // (no SIMD, see docs/build.md) a coordinate-major loop with strided stores measured 1.7x slower.
  const Vec a = k_[0], b = k_[1], c = k_[2], d = k_[3];
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double t = u[i];
    out[i] = a + t * (b + t * (c + t * d));
  }
}

template <int D>
void CubicBezier<D>::sample_uniform(std::span<Vec> out) const noexcept {
  KINEMA_ASSERT(out.size() >= 2, "sample_uniform needs at least two outputs");
  const double step = 1.0 / static_cast<double>(out.size() - 1);
  double* o = &out[0][0];
  const std::size_t n = out.size();
  for (int k = 0; k < D; ++k) {
    const double a = k_[0][k], b = k_[1][k], c = k_[2][k], d = k_[3][k];
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) * step;
      o[i * D + static_cast<std::size_t>(k)] = a + t * (b + t * (c + t * d));
    }
  }
  out[n - 1] = p_[3];
}


template <int D>
double CubicBezier<D>::arc_length(double rel_tol) const noexcept {
  // |c'(u)|^2 is a quartic in u: with c' = b + 2c u + 3d u^2 (power coefficients b, c, d),
  // |c'|^2 = b.b + 4 b.c u + (4 c.c + 6 b.d) u^2 + 12 c.d u^3 + 9 d.d u^4. Integrating the square
  // root of that quartic costs a Horner step and a sqrt per node instead of a vector derivative.
  const Vec& b = k_[1];
  const Vec& c = k_[2];
  const Vec& d = k_[3];
  const double q0 = glm::dot(b, b), q1 = 4.0 * glm::dot(b, c), q2 = 4.0 * glm::dot(c, c) + 6.0 * glm::dot(b, d),
               q3 = 12.0 * glm::dot(c, d), q4 = 9.0 * glm::dot(d, d);
  const auto speed = [=](const double* u, double* out, std::size_t n) {
    std::size_t i = 0;
#if defined(__wasm_simd128__)
    // Two nodes per f64x2: the same operations in the same order as the scalar loop below (so the
    // same bits); clang 14 does not vectorise that loop for wasm.
    for (; i + 2 <= n; i += 2) {
      const v128_t t = wasm_v128_load(u + i);
      v128_t s2 = wasm_f64x2_splat(q4);
      s2 = wasm_f64x2_add(wasm_f64x2_splat(q3), wasm_f64x2_mul(t, s2));
      s2 = wasm_f64x2_add(wasm_f64x2_splat(q2), wasm_f64x2_mul(t, s2));
      s2 = wasm_f64x2_add(wasm_f64x2_splat(q1), wasm_f64x2_mul(t, s2));
      s2 = wasm_f64x2_add(wasm_f64x2_splat(q0), wasm_f64x2_mul(t, s2));
      wasm_v128_store(out + i, wasm_f64x2_sqrt(wasm_f64x2_pmax(wasm_f64x2_splat(0.0), s2)));
    }
#endif
    for (; i < n; ++i) {
      const double t = u[i];
      const double s2 = q0 + t * (q1 + t * (q2 + t * (q3 + t * q4)));
      out[i] = std::sqrt(s2 > 0.0 ? s2 : 0.0);
    }
  };
  // The speed's sharpest bends are at its minima (near-cusps), where it looks like
  // sqrt(a + b x^2): almost |x| except within w = sqrt(a / b) of the minimum. A rule that straddles
  // such a bend is poor, and a coarse rule and its halves can agree by accident while both are
  // wrong. So the curve is cut at the extrema of the speed (the roots of the derivative of |c'|^2,
  // a cubic), which leaves pieces of monotone speed, and each piece whose slow end is much slower
  // than its fast end is graded toward the slow end: panels of widths w, 4w, 16w, ..., on each of
  // which the speed changes by a bounded factor and the adaptive rule is reliable.
  // Below 1e-7 the first level of each panel is split regardless too: at 1e-9, one cubic in 20 000
  // (a gentle minimum, speed 24 down to 6.9) still stopped early by accident without it.
  const int forced = rel_tol >= 1e-7 ? 1 : 2;
  // Coordinates so large that |c'|^2 overflows: the general path reports the infinite length.
  if (!std::isfinite(q0 + q1 + q2 + q3 + q4)) return curve::arc_length(*this, 0.0, 1.0, rel_tol);
  std::array<double, 3> roots{};
  const int count = solve_cubic(q1, 2.0 * q2, 3.0 * q3, 4.0 * q4, roots, false);  // cuts need no polish
  double cuts[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  int n = 1;
  for (int i = 0; i < count; ++i)
    if (roots[static_cast<std::size_t>(i)] > 1e-9 && roots[static_cast<std::size_t>(i)] < 1.0 - 1e-9)
      cuts[n++] = roots[static_cast<std::size_t>(i)];
  cuts[n] = 1.0;
  // One error budget for the whole curve, shared by the panels in proportion to their width, and
  // at least a thousandth of it for the narrow graded panels (there are at most about 40): a
  // panel's own relative tolerance would be unreachable beside a cusp, where the speed computed
  // from the expanded quartic is rounding noise of about sqrt(eps |c'|^2).
  double whole[4] = {0.0, 0.0, 0.0, 0.0}, estimate = 0.0;
  for (int i = 0; i < n; ++i) estimate += whole[i] = detail::gauss_legendre_8(speed, cuts[i], cuts[i + 1]);
  const double budget = 0.3 * rel_tol * estimate;
  const auto panel = [&](double x0, double x1) {
    return integrate_speed_to(speed, x0, x1, budget * std::max(x1 - x0, 1e-3), forced);
  };
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const double lo = cuts[i], hi = cuts[i + 1];
    double ends[2] = {lo, hi}, sp[2];
    speed(ends, sp, 2);
    const bool slow_start = sp[0] <= sp[1];
    const double slow = slow_start ? sp[0] : sp[1], fast = slow_start ? sp[1] : sp[0];
    const double h = hi - lo;
    // Where a speed rising steadily from `slow` to `fast` over the piece doubles its slow value.
    const double w = std::max(1e-12 * h, fast > slow ? h * slow / (fast - slow) : h);
    if (w >= 0.25 * h) {
      // An ungraded piece starts from the rule already computed for the estimate.
      total += detail::adaptive_length(speed, lo, hi, whole[i], std::max(budget * h, 1e-300), 24, forced - 1);
      continue;
    }
    double from = 0.0;
    for (double to = w; from < h; to = std::min(h, 4.0 * to)) {
      total += slow_start ? panel(lo + from, lo + to) : panel(hi - to, hi - from);
      from = to;
    }
  }
  return total;
}

template <int D>
BezierCurve<D> CubicBezier<D>::to_bezier() const {
  return *BezierCurve<D>::create({p_[0], p_[1], p_[2], p_[3]});
}

template class BezierCurve<1>;
template class BezierCurve<2>;
template class BezierCurve<3>;
template class CubicBezier<1>;
template class CubicBezier<2>;
template class CubicBezier<3>;

}  // namespace kinema::curve
