// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Catmull-Rom splines through every one of their points, with the parametrisation of Yuksel,
// Schaefer and Keyser 2011 ("On the parameterization of Catmull-Rom curves"): knot intervals
// |p_{i+1} - p_i|^alpha, alpha = 0 uniform, 0.5 centripetal (no cusps or self-intersections within
// a segment), 1 chordal. An open spline adds the phantom end points 2 p_0 - p_1 and
// 2 p_{n-1} - p_{n-2} so that it starts and ends at its first and last points; a closed one wraps.
// The parameter u runs over [0, segments]: u = i + s is the local parameter s of segment i, which
// goes from point i to point i + 1.
#include <array>
#include <span>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/curve/bezier.h"
#include "kinema/curve/spline.h"

namespace kinema::curve {

template <int D>
class CatmullRomSpline {
 public:
  using Vec = VecN<D>;

  /// The spline through `points` (at least 2, or 3 when closed) with parameter alpha in [0, 1].
  /// With alpha > 0, consecutive points must differ (their knot interval would be zero).
  static Result<CatmullRomSpline> create(std::vector<Vec> points, double alpha = 0.5, bool closed = false);

  [[nodiscard]] const std::vector<Vec>& points() const noexcept { return points_; }
  [[nodiscard]] double alpha() const noexcept { return alpha_; }
  [[nodiscard]] bool closed() const noexcept { return closed_; }
  [[nodiscard]] std::size_t segment_count() const noexcept { return segments_.size(); }
  [[nodiscard]] Domain domain() const noexcept { return {0.0, static_cast<double>(segments_.size())}; }
  /// Segment i as a cubic Bezier over its local parameter.
  [[nodiscard]] const CubicBezier<D>& segment(std::size_t i) const noexcept { return segments_[i]; }
  /// The four points p_{i-1}, p_i, p_{i+1}, p_{i+2} that shape segment i (phantoms at open ends).
  [[nodiscard]] std::array<Vec, 4> segment_points(std::size_t i) const noexcept;

  [[nodiscard]] Vec evaluate(double u) const noexcept;
  /// dc/du with respect to the segment-indexed parameter u.
  [[nodiscard]] Vec derivative(double u) const noexcept;
  [[nodiscard]] Vec second_derivative(double u) const noexcept;
  void evaluate(std::span<const double> u, std::span<Vec> out) const noexcept;

  /// The weight of each point in c(u) (weights.size() == points().size()); the weights sum to 1
  /// and c(u) = sum_j weights[j] p_j. These are the spline's basis functions for the studio plot.
  void basis(double u, std::span<double> weights) const noexcept;

  /// The cumulative knots t_0 = 0, t_{i+1} = t_i + |p_{i+1} - p_i|^alpha of the points.
  [[nodiscard]] std::vector<double> knots() const;
  /// The same curve as a cubic spline over its knots, where it is C1 for every alpha. (Over the
  /// segment-indexed u it is C1 for alpha = 0 and G1 otherwise.)
  [[nodiscard]] BezierSpline<D> to_bezier_spline() const;

  CatmullRomSpline() = default;

 private:
  [[nodiscard]] std::size_t locate(double u, double& s) const noexcept;

  std::vector<Vec> points_;
  double alpha_ = 0.5;
  bool closed_ = false;
  std::vector<CubicBezier<D>> segments_;
  // Bezier control point k of segment i = sum_j weights_[i][k][j] * segment_points(i)[j].
  std::vector<std::array<std::array<double, 4>, 4>> weights_;
};

}  // namespace kinema::curve
