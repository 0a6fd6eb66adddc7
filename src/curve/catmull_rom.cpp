// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/catmull_rom.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "curve/validate.h"
#include "kinema/core/assert.h"
#include "kinema/core/format.h"
#include "kinema/curve/convert.h"

namespace kinema::curve {

template <int D>
Result<CatmullRomSpline<D>> CatmullRomSpline<D>::create(std::vector<Vec> points, double alpha, bool closed) {
  if (auto s = detail::check_count(points.size(), closed ? 3 : 2, "points", "a Catmull-Rom spline"); !s)
    return tl::unexpected(s.error());
  if (auto s = detail::check_finite<D>(points, "point"); !s) return tl::unexpected(s.error());
  if (!(alpha >= 0.0 && alpha <= 1.0))
    return fail("alpha must be in [0, 1] (0 uniform, 0.5 centripetal, 1 chordal), got " + to_text(alpha));
  const std::size_t n = points.size();
  if (alpha > 0.0)
    for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i)
      if (points[i] == points[(i + 1) % n])
        return fail("points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                    " are equal: with alpha > 0 consecutive points must differ");
  CatmullRomSpline c;
  c.points_ = std::move(points);
  c.alpha_ = alpha;
  c.closed_ = closed;
  const std::size_t segs = closed ? n : n - 1;
  for (std::size_t i = 0; i < segs; ++i) {
    const auto q = c.segment_points(i);
    const double d0 = catmull_rom_interval<D>(q[0], q[1], alpha);
    const double d1 = catmull_rom_interval<D>(q[1], q[2], alpha);
    const double d2 = catmull_rom_interval<D>(q[2], q[3], alpha);
    // The tangents of catmull_rom_to_hermite as weights of q0..q3, so the basis can be plotted.
    const std::array<double, 4> m1{d1 * (-1.0 / d0 + 1.0 / (d0 + d1)), d1 * (1.0 / d0 - 1.0 / d1),
                                   d1 * (-1.0 / (d0 + d1) + 1.0 / d1), 0.0};
    const std::array<double, 4> m2{0.0, d1 * (-1.0 / d1 + 1.0 / (d1 + d2)), d1 * (1.0 / d1 - 1.0 / d2),
                                   d1 * (-1.0 / (d1 + d2) + 1.0 / d2)};
    std::array<std::array<double, 4>, 4> w{};
    for (int j = 0; j < 4; ++j) {
      const double e1 = j == 1 ? 1.0 : 0.0, e2 = j == 2 ? 1.0 : 0.0;
      w[0][j] = e1;
      w[1][j] = e1 + m1[j] / 3.0;
      w[2][j] = e2 - m2[j] / 3.0;
      w[3][j] = e2;
    }
    c.weights_.push_back(w);
    c.segments_.push_back(to_bezier(catmull_rom_to_hermite<D>(q[0], q[1], q[2], q[3], alpha)));
  }
  return c;
}

template <int D>
std::array<typename CatmullRomSpline<D>::Vec, 4> CatmullRomSpline<D>::segment_points(std::size_t i) const noexcept {
  const std::size_t n = points_.size();
  if (closed_) return {points_[(i + n - 1) % n], points_[i], points_[(i + 1) % n], points_[(i + 2) % n]};
  const Vec before = i == 0 ? 2.0 * points_[0] - points_[1] : points_[i - 1];
  const Vec after = i + 2 >= n ? 2.0 * points_[n - 1] - points_[n - 2] : points_[i + 2];
  return {before, points_[i], points_[i + 1], after};
}

template <int D>
std::size_t CatmullRomSpline<D>::locate(double u, double& s) const noexcept {
  const double last = static_cast<double>(segments_.size() - 1);
  const double i = std::clamp(std::floor(u), 0.0, last);
  s = u - i;
  return static_cast<std::size_t>(i);
}

template <int D>
typename CatmullRomSpline<D>::Vec CatmullRomSpline<D>::evaluate(double u) const noexcept {
  double s = 0.0;
  const std::size_t i = locate(u, s);
  return segments_[i].evaluate(s);
}

template <int D>
typename CatmullRomSpline<D>::Vec CatmullRomSpline<D>::derivative(double u) const noexcept {
  double s = 0.0;
  const std::size_t i = locate(u, s);
  return segments_[i].derivative(s);
}

template <int D>
typename CatmullRomSpline<D>::Vec CatmullRomSpline<D>::second_derivative(double u) const noexcept {
  double s = 0.0;
  const std::size_t i = locate(u, s);
  return segments_[i].second_derivative(s);
}

template <int D>
void CatmullRomSpline<D>::evaluate(std::span<const double> u, std::span<Vec> out) const noexcept {
  KINEMA_ASSERT(out.size() >= u.size(), "CatmullRomSpline::evaluate needs one output per parameter");
  // A cursor on the segment, as in BezierSpline: increasing parameters skip the floor() (a libm
  // call on baseline x86-64) and the clamp.
  const double last = static_cast<double>(segments_.size() - 1);
  double lo = 0.0;
  const CubicBezier<D>* c = &segments_[0];
  for (std::size_t j = 0; j < u.size(); ++j) {
    const double x = u[j];
    if (!(x >= lo && (x < lo + 1.0 || lo == last))) {
      double s = 0.0;
      const std::size_t i = locate(x, s);
      lo = static_cast<double>(i);
      c = &segments_[i];
    }
    out[j] = c->evaluate(x - lo);
  }
}

template <int D>
void CatmullRomSpline<D>::basis(double u, std::span<double> weights) const noexcept {
  KINEMA_ASSERT(weights.size() == points_.size(), "CatmullRomSpline::basis needs one weight per point");
  std::fill(weights.begin(), weights.end(), 0.0);
  double s = 0.0;
  const std::size_t i = locate(u, s);
  std::array<double, 4> b{};
  bernstein_all(3, s, b);
  const std::size_t n = points_.size();
  for (int j = 0; j < 4; ++j) {
    double wj = 0.0;
    for (int k = 0; k < 4; ++k) wj += b[static_cast<std::size_t>(k)] * weights_[i][static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
    // Which original points slot j stands for; an open end's phantom is 2 p_end - p_next.
    const auto slot = static_cast<std::ptrdiff_t>(i) + j - 1;
    if (closed_) {
      weights[static_cast<std::size_t>((slot + static_cast<std::ptrdiff_t>(n)) % static_cast<std::ptrdiff_t>(n))] += wj;
    } else if (slot < 0) {
      weights[0] += 2.0 * wj;
      weights[1] -= wj;
    } else if (slot >= static_cast<std::ptrdiff_t>(n)) {
      weights[n - 1] += 2.0 * wj;
      weights[n - 2] -= wj;
    } else {
      weights[static_cast<std::size_t>(slot)] += wj;
    }
  }
}

template <int D>
std::vector<double> CatmullRomSpline<D>::knots() const {
  std::vector<double> t{0.0};
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto q = segment_points(i);
    t.push_back(t.back() + catmull_rom_interval<D>(q[1], q[2], alpha_));
  }
  return t;
}

template <int D>
BezierSpline<D> CatmullRomSpline<D>::to_bezier_spline() const {
  std::vector<BezierCurve<D>> curves;
  for (const auto& seg : segments_) curves.push_back(seg.to_bezier());
  auto s = BezierSpline<D>::create(std::move(curves), knots(), Continuity::kC1);
  KINEMA_ASSERT(s.has_value(), "a valid Catmull-Rom spline has increasing knots");
  return *s;
}

template class CatmullRomSpline<1>;
template class CatmullRomSpline<2>;
template class CatmullRomSpline<3>;

}  // namespace kinema::curve
