// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Piecewise splines: Bezier segments of one degree joined end to end over breakpoints
// u_0 < u_1 < ... < u_k. Segment i covers [u_i, u_{i+1}] and is evaluated at the local parameter
// s = (u - u_i) / (u_{i+1} - u_i), so derivatives are with respect to the global u. Every spline
// type of the module (Hermite, Catmull-Rom, B-spline, Bezier) converts exactly to this form, and
// measure_continuity() reads off what each joint actually achieves.
#include <span>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/curve/bezier.h"
#include "kinema/curve/hermite.h"

namespace kinema::curve {

/// Parametric continuity at a joint: C0 the positions meet, C1 the first derivatives too, C2 the
/// second derivatives too. kNone: the pieces do not even meet.
enum class Continuity : int { kNone = -1, kC0 = 0, kC1 = 1, kC2 = 2 };

/// "C0", "C1", "C2" or "none".
const char* to_string(Continuity c) noexcept;

template <int D>
class BezierSpline {
 public:
  using Vec = VecN<D>;

  /// Segments of one degree over breakpoints (segments.size() + 1 of them, strictly increasing),
  /// with the continuity the builder promises at every joint.
  static Result<BezierSpline> create(std::vector<BezierCurve<D>> segments, std::vector<double> breaks,
                                     Continuity claimed);
  /// Cubic segments over the breakpoints 0, 1, ..., segments.size().
  static Result<BezierSpline> from_cubics(std::span<const CubicBezier<D>> segments, Continuity claimed);

  [[nodiscard]] Domain domain() const noexcept { return {breaks_.front(), breaks_.back()}; }
  [[nodiscard]] int degree() const noexcept { return segments_.front().degree(); }
  [[nodiscard]] std::size_t segment_count() const noexcept { return segments_.size(); }
  [[nodiscard]] const BezierCurve<D>& segment(std::size_t i) const noexcept { return segments_[i]; }
  [[nodiscard]] const std::vector<BezierCurve<D>>& segments() const noexcept { return segments_; }
  /// Breakpoints u_0 .. u_k.
  [[nodiscard]] const std::vector<double>& breaks() const noexcept { return breaks_; }
  /// What the builder promised at every joint.
  [[nodiscard]] Continuity claimed_continuity() const noexcept { return claimed_; }

  /// The segment that holds u (the later one at a breakpoint; u clamped to the domain).
  [[nodiscard]] std::size_t segment_at(double u) const noexcept;
  [[nodiscard]] Vec evaluate(double u) const noexcept;
  [[nodiscard]] Vec derivative(double u) const noexcept;
  [[nodiscard]] Vec second_derivative(double u) const noexcept;
  /// out[i] = c(u[i]) for parameters in any order (the cubic case uses the power form).
  void evaluate(std::span<const double> u, std::span<Vec> out) const noexcept;
  /// Length of the whole spline.
  [[nodiscard]] double arc_length(double rel_tol = 1e-9) const;

  BezierSpline() = default;

 private:
  std::vector<BezierCurve<D>> segments_;
  std::vector<CubicBezier<D>> cubics_;  // the same segments in power form, when the degree is 3
  std::vector<double> breaks_;
  Continuity claimed_ = Continuity::kC0;
};

/// What a joint of a spline achieves, measured on its two one-sided limits.
struct JointContinuity {
  double u = 0.0;                      ///< Parameter of the joint.
  double position_gap = 0.0;           ///< |c(u-) - c(u+)|.
  double tangent_gap = 0.0;            ///< |c'(u-) - c'(u+)|.
  double second_derivative_gap = 0.0;  ///< |c''(u-) - c''(u+)|.
  double unit_tangent_gap = 0.0;       ///< |T(u-) - T(u+)|, the geometric (G1) tangent gap.
  double curvature_gap = 0.0;          ///< |kappa(u-) - kappa(u+)|, curvature in 1/units.
  Continuity achieved = Continuity::kNone;  ///< Highest C^k whose gaps are all within rounding.
  bool g1 = false;                     ///< Unit tangents agree (geometric continuity).
};

/// Measures every interior joint of the spline. A gap counts as closed when it is below
/// 1e-9 times the size of the quantities compared (and 1e-9 absolute).
template <int D>
std::vector<JointContinuity> measure_continuity(const BezierSpline<D>& spline);

/// The weakest continuity over all joints (C2 for a single segment).
Continuity weakest(std::span<const JointContinuity> joints) noexcept;

/// A cubic Bezier spline from its control polygon b_0 .. b_{3k} (k >= 1 segments; the joints are
/// b_0, b_3, ...), made to have the requested continuity: C0 keeps every point; C1 moves each
/// outgoing handle b_{3j+1} to mirror the incoming one (2 b_{3j} - b_{3j-1}); C2 keeps only the
/// joints and solves for the handles of the natural C2 spline through them.
template <int D>
Result<BezierSpline<D>> cubic_bezier_spline(std::span<const VecN<D>> control_points, Continuity continuity);

/// A cubic spline through the points (at least 2) with the requested continuity over the
/// breakpoints 0, 1, ...: C0 joins straight segments, C1 uses the uniform Catmull-Rom tangents
/// (p_{i+1} - p_{i-1})/2, C2 is the natural cubic spline (zero second derivative at the ends).
template <int D>
Result<BezierSpline<D>> interpolating_spline(std::span<const VecN<D>> points, Continuity continuity);

/// A piecewise Hermite spline with one tangent per point: C1 over breakpoints 0, 1, ...
template <int D>
Result<BezierSpline<D>> hermite_spline(std::span<const VecN<D>> points, std::span<const VecN<D>> tangents);

/// A piecewise Hermite spline with separate incoming and outgoing tangents per point: C0 where they
/// differ, C1 where they agree (the claim is the weakest joint).
template <int D>
Result<BezierSpline<D>> hermite_spline(std::span<const VecN<D>> points, std::span<const VecN<D>> tangents_in,
                                       std::span<const VecN<D>> tangents_out);

/// The tangents dc/du of the natural cubic spline through the points at unit spacing (2 or more).
template <int D>
std::vector<VecN<D>> natural_spline_tangents(std::span<const VecN<D>> points);

}  // namespace kinema::curve
