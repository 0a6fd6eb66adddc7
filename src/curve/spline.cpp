// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/spline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "curve/validate.h"
#include "kinema/core/assert.h"
#include "kinema/curve/arc_length.h"
#include "kinema/curve/convert.h"
#include "kinema/curve/frames.h"

namespace kinema::curve {

const char* to_string(Continuity c) noexcept {
  switch (c) {
    case Continuity::kC0: return "C0";
    case Continuity::kC1: return "C1";
    case Continuity::kC2: return "C2";
    case Continuity::kNone: break;
  }
  return "none";
}

template <int D>
Result<BezierSpline<D>> BezierSpline<D>::create(std::vector<BezierCurve<D>> segments, std::vector<double> breaks,
                                                Continuity claimed) {
  if (segments.empty()) return fail("a spline needs at least one segment");
  if (breaks.size() != segments.size() + 1)
    return fail("a spline of " + std::to_string(segments.size()) + " segments needs " +
                std::to_string(segments.size() + 1) + " breakpoints, got " + std::to_string(breaks.size()));
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    if (!std::isfinite(breaks[i])) return fail("breakpoint " + std::to_string(i) + " is not a finite number");
    if (i > 0 && !(breaks[i] > breaks[i - 1]))
      return fail("breakpoints must increase: breakpoint " + std::to_string(i) + " is not after breakpoint " +
                  std::to_string(i - 1));
  }
  for (std::size_t i = 1; i < segments.size(); ++i)
    if (segments[i].degree() != segments[0].degree())
      return fail("segment " + std::to_string(i) + " has degree " + std::to_string(segments[i].degree()) +
                  ", segment 0 has degree " + std::to_string(segments[0].degree()));
  BezierSpline s;
  s.segments_ = std::move(segments);
  s.breaks_ = std::move(breaks);
  s.claimed_ = claimed;
  if (s.segments_[0].degree() == 3)
    for (const auto& seg : s.segments_) {
      const auto& p = seg.control_points();
      s.cubics_.emplace_back(p[0], p[1], p[2], p[3]);
    }
  return s;
}

template <int D>
Result<BezierSpline<D>> BezierSpline<D>::from_cubics(std::span<const CubicBezier<D>> segments, Continuity claimed) {
  std::vector<BezierCurve<D>> curves;
  std::vector<double> breaks;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& p = segments[i].control_points();
    auto c = BezierCurve<D>::create({p[0], p[1], p[2], p[3]});
    if (!c) return tl::unexpected(c.error().within("segment " + std::to_string(i)));
    curves.push_back(std::move(*c));
    breaks.push_back(static_cast<double>(i));
  }
  breaks.push_back(static_cast<double>(segments.size()));
  return create(std::move(curves), std::move(breaks), claimed);
}

template <int D>
std::size_t BezierSpline<D>::segment_at(double u) const noexcept {
  const auto it = std::upper_bound(breaks_.begin() + 1, breaks_.end() - 1, u);
  return static_cast<std::size_t>(std::distance(breaks_.begin() + 1, it));
}

template <int D>
typename BezierSpline<D>::Vec BezierSpline<D>::evaluate(double u) const noexcept {
  const std::size_t i = segment_at(u);
  const double s = (u - breaks_[i]) / (breaks_[i + 1] - breaks_[i]);
  return cubics_.empty() ? segments_[i].evaluate(s) : cubics_[i].evaluate(s);
}

template <int D>
typename BezierSpline<D>::Vec BezierSpline<D>::derivative(double u) const noexcept {
  const std::size_t i = segment_at(u);
  const double h = breaks_[i + 1] - breaks_[i];
  const double s = (u - breaks_[i]) / h;
  return (cubics_.empty() ? segments_[i].derivative(s) : cubics_[i].derivative(s)) / h;
}

template <int D>
typename BezierSpline<D>::Vec BezierSpline<D>::second_derivative(double u) const noexcept {
  const std::size_t i = segment_at(u);
  const double h = breaks_[i + 1] - breaks_[i];
  const double s = (u - breaks_[i]) / h;
  return (cubics_.empty() ? segments_[i].second_derivative(s) : cubics_[i].second_derivative(s)) / (h * h);
}

template <int D>
void BezierSpline<D>::evaluate(std::span<const double> u, std::span<Vec> out) const noexcept {
  KINEMA_ASSERT(out.size() >= u.size(), "BezierSpline::evaluate needs one output per parameter");
  // A cursor on the segment: increasing parameters (the usual batch) never search. One loop for
  // both forms of the pieces (power form for cubics, de Casteljau otherwise).
  const std::size_t last = segments_.size() - 1;
  const auto run = [&](const auto& pieces) {
    std::size_t i = 0;
    double lo = breaks_[0], hi = breaks_[1], width = hi - lo;
    for (std::size_t j = 0; j < u.size(); ++j) {
      const double x = u[j];
      if (!(x >= lo && (x < hi || i == last))) {
        i = segment_at(x);
        lo = breaks_[i];
        hi = breaks_[i + 1];
        width = hi - lo;
      }
      out[j] = pieces[i].evaluate((x - lo) / width);
    }
  };
  if (cubics_.empty()) run(segments_);
  else run(cubics_);
}

template <int D>
double BezierSpline<D>::arc_length(double rel_tol) const {
  double total = 0.0;
  for (std::size_t i = 0; i < segments_.size(); ++i)
    total += curve::arc_length(*this, breaks_[i], breaks_[i + 1], rel_tol);
  return total;
}

namespace {
bool closed(double gap, double a, double b) { return gap <= 1e-9 * std::max({1.0, a, b}); }

template <int D>
VecN<D> unit(const VecN<D>& v) {
  const double l = glm::length(v);
  return l > 0.0 ? v / l : v;
}
}  // namespace

template <int D>
std::vector<JointContinuity> measure_continuity(const BezierSpline<D>& spline) {
  std::vector<JointContinuity> joints;
  const auto& br = spline.breaks();
  for (std::size_t i = 0; i + 1 < spline.segment_count(); ++i) {
    const auto& a = spline.segment(i);
    const auto& b = spline.segment(i + 1);
    const double ha = br[i + 1] - br[i], hb = br[i + 2] - br[i + 1];
    const VecN<D> pa = a.evaluate(1.0), pb = b.evaluate(0.0);
    const VecN<D> da = a.derivative(1.0) / ha, db = b.derivative(0.0) / hb;
    const VecN<D> sa = a.second_derivative(1.0) / (ha * ha), sb = b.second_derivative(0.0) / (hb * hb);
    JointContinuity j;
    j.u = br[i + 1];
    j.position_gap = glm::length(pa - pb);
    j.tangent_gap = glm::length(da - db);
    j.second_derivative_gap = glm::length(sa - sb);
    j.unit_tangent_gap = glm::length(unit<D>(da) - unit<D>(db));
    const double ka = curvature<D>(da, sa), kb = curvature<D>(db, sb);
    j.curvature_gap = std::abs(ka - kb);
    const double scale = std::max(glm::length(pa), glm::length(pb));
    if (closed(j.position_gap, scale, scale)) {
      j.achieved = Continuity::kC0;
      if (closed(j.tangent_gap, glm::length(da), glm::length(db))) {
        j.achieved = Continuity::kC1;
        if (closed(j.second_derivative_gap, glm::length(sa), glm::length(sb))) j.achieved = Continuity::kC2;
      }
      j.g1 = glm::length(da) > 0.0 && glm::length(db) > 0.0 && j.unit_tangent_gap <= 1e-9;
    }
    joints.push_back(j);
  }
  return joints;
}

Continuity weakest(std::span<const JointContinuity> joints) noexcept {
  Continuity c = Continuity::kC2;
  for (const auto& j : joints)
    if (static_cast<int>(j.achieved) < static_cast<int>(c)) c = j.achieved;
  return c;
}

template <int D>
std::vector<VecN<D>> natural_spline_tangents(std::span<const VecN<D>> x) {
  // Tridiagonal system for the tangents m_i of the natural C2 spline at unit spacing:
  //   2 m_0 + m_1 = 3 (x_1 - x_0),  m_{i-1} + 4 m_i + m_{i+1} = 3 (x_{i+1} - x_{i-1}),
  //   m_{k-1} + 2 m_k = 3 (x_k - x_{k-1}); solved by the Thomas algorithm (diagonally dominant).
  const std::size_t n = x.size();
  std::vector<VecN<D>> m(n, VecN<D>(0.0));
  if (n < 2) return m;
  std::vector<double> c(n);  // modified super-diagonal
  std::vector<VecN<D>> d(n);
  auto diag = [&](std::size_t i) { return (i == 0 || i == n - 1) ? 2.0 : 4.0; };
  auto rhs = [&](std::size_t i) {
    if (i == 0) return 3.0 * (x[1] - x[0]);
    if (i == n - 1) return 3.0 * (x[n - 1] - x[n - 2]);
    return 3.0 * (x[i + 1] - x[i - 1]);
  };
  c[0] = 1.0 / diag(0);
  d[0] = rhs(0) / diag(0);
  for (std::size_t i = 1; i < n; ++i) {
    const double denom = diag(i) - c[i - 1];
    c[i] = 1.0 / denom;
    d[i] = (rhs(i) - d[i - 1]) / denom;
  }
  m[n - 1] = d[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) m[i] = d[i] - c[i] * m[i + 1];
  return m;
}

template <int D>
Result<BezierSpline<D>> hermite_spline(std::span<const VecN<D>> points, std::span<const VecN<D>> tangents_in,
                                       std::span<const VecN<D>> tangents_out) {
  if (auto s = detail::check_count(points.size(), 2, "points", "a Hermite spline"); !s) return tl::unexpected(s.error());
  if (tangents_in.size() != points.size() || tangents_out.size() != points.size())
    return fail("a Hermite spline needs one tangent per point: " + std::to_string(points.size()) + " points, " +
                std::to_string(tangents_out.size()) + " tangents");
  if (auto s = detail::check_finite<D>(points, "point"); !s) return tl::unexpected(s.error());
  if (auto s = detail::check_finite<D>(tangents_in, "tangent"); !s) return tl::unexpected(s.error());
  if (auto s = detail::check_finite<D>(tangents_out, "tangent"); !s) return tl::unexpected(s.error());
  std::vector<CubicBezier<D>> segs;
  bool smooth = true;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    segs.push_back(to_bezier(HermiteSegment<D>{points[i], tangents_out[i], points[i + 1], tangents_in[i + 1]}));
    if (i > 0 && tangents_in[i] != tangents_out[i]) smooth = false;
  }
  return BezierSpline<D>::from_cubics(segs, smooth ? Continuity::kC1 : Continuity::kC0);
}

template <int D>
Result<BezierSpline<D>> hermite_spline(std::span<const VecN<D>> points, std::span<const VecN<D>> tangents) {
  return hermite_spline<D>(points, tangents, tangents);
}

template <int D>
Result<BezierSpline<D>> interpolating_spline(std::span<const VecN<D>> points, Continuity continuity) {
  if (auto s = detail::check_count(points.size(), 2, "points", "an interpolating spline"); !s)
    return tl::unexpected(s.error());
  if (auto s = detail::check_finite<D>(points, "point"); !s) return tl::unexpected(s.error());
  const std::size_t n = points.size();
  std::vector<VecN<D>> m(n);
  switch (continuity) {
    case Continuity::kC0: {
      std::vector<CubicBezier<D>> segs;
      for (std::size_t i = 0; i + 1 < n; ++i) {
        const VecN<D> a = points[i], b = points[i + 1];
        segs.emplace_back(a, a + (b - a) / 3.0, b - (b - a) / 3.0, b);
      }
      return BezierSpline<D>::from_cubics(segs, Continuity::kC0);
    }
    case Continuity::kC1:
      for (std::size_t i = 0; i < n; ++i) {
        const VecN<D> prev = i == 0 ? 2.0 * points[0] - points[1] : points[i - 1];
        const VecN<D> next = i == n - 1 ? 2.0 * points[n - 1] - points[n - 2] : points[i + 1];
        m[i] = (next - prev) / 2.0;
      }
      break;
    case Continuity::kC2:
      m = natural_spline_tangents<D>(points);
      break;
    case Continuity::kNone:
      return fail("an interpolating spline needs C0, C1 or C2");
  }
  auto s = hermite_spline<D>(points, m);
  if (!s) return s;
  return BezierSpline<D>::create(s->segments(), s->breaks(), continuity);
}

template <int D>
Result<BezierSpline<D>> cubic_bezier_spline(std::span<const VecN<D>> b, Continuity continuity) {
  if (b.size() < 4 || (b.size() - 1) % 3 != 0)
    return fail("a cubic Bezier spline needs 3k + 1 control points (4, 7, 10, ...), got " + std::to_string(b.size()));
  if (auto s = detail::check_finite<D>(b, "control point"); !s) return tl::unexpected(s.error());
  const std::size_t k = (b.size() - 1) / 3;
  std::vector<VecN<D>> p(b.begin(), b.end());
  switch (continuity) {
    case Continuity::kC0:
      break;
    case Continuity::kC1:
      for (std::size_t j = 1; j < k; ++j) p[3 * j + 1] = 2.0 * p[3 * j] - p[3 * j - 1];
      break;
    case Continuity::kC2: {
      std::vector<VecN<D>> joints;
      for (std::size_t j = 0; j <= k; ++j) joints.push_back(p[3 * j]);
      auto s = interpolating_spline<D>(joints, Continuity::kC2);
      return s;
    }
    case Continuity::kNone:
      return fail("a cubic Bezier spline needs C0, C1 or C2");
  }
  std::vector<CubicBezier<D>> segs;
  for (std::size_t j = 0; j < k; ++j) segs.emplace_back(p[3 * j], p[3 * j + 1], p[3 * j + 2], p[3 * j + 3]);
  return BezierSpline<D>::from_cubics(segs, continuity);
}

#define KINEMA_INSTANTIATE_SPLINE(D)                                                                             \
  template class BezierSpline<D>;                                                                                \
  template std::vector<JointContinuity> measure_continuity<D>(const BezierSpline<D>&);                          \
  template std::vector<VecN<D>> natural_spline_tangents<D>(std::span<const VecN<D>>);                           \
  template Result<BezierSpline<D>> hermite_spline<D>(std::span<const VecN<D>>, std::span<const VecN<D>>,        \
                                                     std::span<const VecN<D>>);                                 \
  template Result<BezierSpline<D>> hermite_spline<D>(std::span<const VecN<D>>, std::span<const VecN<D>>);       \
  template Result<BezierSpline<D>> interpolating_spline<D>(std::span<const VecN<D>>, Continuity);               \
  template Result<BezierSpline<D>> cubic_bezier_spline<D>(std::span<const VecN<D>>, Continuity);
KINEMA_INSTANTIATE_SPLINE(1)
KINEMA_INSTANTIATE_SPLINE(2)
KINEMA_INSTANTIATE_SPLINE(3)

}  // namespace kinema::curve
