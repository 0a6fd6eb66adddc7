// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Easing: functions of the progress x in [0, 1] that start at 0 and end at 1. The Penner families
// (Robert Penner, "Motion, Tweening, and Easing", 2002, in the forms of easings.net), the CSS Easing
// Functions Level 1 keywords, CSS cubic-bezier() and CSS steps().
#include <cstdint>
#include <optional>
#include <string_view>

namespace kinema::anim {

/// An easing preset. `In` accelerates from rest, `Out` decelerates to rest, `InOut` does both.
enum class Ease : std::uint8_t {
  Linear,
  SineIn, SineOut, SineInOut,
  QuadIn, QuadOut, QuadInOut,
  CubicIn, CubicOut, CubicInOut,
  QuartIn, QuartOut, QuartInOut,
  QuintIn, QuintOut, QuintInOut,
  ExpoIn, ExpoOut, ExpoInOut,
  CircIn, CircOut, CircInOut,
  BackIn, BackOut, BackInOut,
  ElasticIn, ElasticOut, ElasticInOut,
  BounceIn, BounceOut, BounceInOut,
  CssEase, CssEaseIn, CssEaseOut, CssEaseInOut,  ///< CSS keywords: cubic-bezier(.25,.1,.25,1) etc.
  Count
};

/// The eased progress for x in [0, 1] (x outside is clamped). Back and elastic overshoot [0, 1].
double ease(Ease e, double x) noexcept;

/// The camelCase name used in files and the studio ("quadInOut", "cssEase", "linear").
const char* to_string(Ease e) noexcept;
/// The preset with that name, or nothing.
std::optional<Ease> ease_from_string(std::string_view name) noexcept;

/// CSS cubic-bezier(x1, y1, x2, y2): the curve from (0,0) to (1,1) with those two control points,
/// read as y at the parameter u where x(u) = x. x1 and x2 must lie in [0, 1] (as CSS requires), which
/// makes x(u) monotonic; solved by Newton's method guarded by bisection, so near-vertical handles
/// (x1 = x2 = 0, say) converge too.
struct CubicBezierEasing {
  double x1 = 0.25, y1 = 0.1, x2 = 0.25, y2 = 1.0;  ///< The CSS `ease` curve by default.

  double operator()(double x) const noexcept;
  /// The parameter u in [0, 1] with x(u) = x, to 1e-12 in x.
  double solve_u(double x) const noexcept;
};

/// Solves x(u) = x for the monotonic cubic Bezier x(u) with x(0) = 0, x(1) = 1 and inner control
/// values a, b (in [0, 1]): Newton from a linear guess, falling back to bisection whenever a step
/// leaves the bracket. Shared by CSS easing and key-frame Bezier segments.
double solve_monotonic_bezier(double a, double b, double x) noexcept;

/// Where the jumps of CSS steps(n, position) are.
enum class StepPosition : std::uint8_t { JumpStart, JumpEnd, JumpNone, JumpBoth };

/// CSS steps(n, position) for x in [0, 1] (CSS Easing Functions Level 1, section 3.4). n >= 1
/// (n >= 2 for JumpNone); smaller n is raised to the minimum.
double steps(double x, int n, StepPosition position = StepPosition::JumpEnd) noexcept;

}  // namespace kinema::anim
