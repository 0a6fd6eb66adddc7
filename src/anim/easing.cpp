// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/easing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace kinema::anim {
namespace {

constexpr double kPi = std::numbers::pi;

double bounce_out(double x) noexcept {
  constexpr double n1 = 7.5625;
  constexpr double d1 = 2.75;
  if (x < 1.0 / d1) return n1 * x * x;
  if (x < 2.0 / d1) {
    x -= 1.5 / d1;
    return n1 * x * x + 0.75;
  }
  if (x < 2.5 / d1) {
    x -= 2.25 / d1;
    return n1 * x * x + 0.9375;
  }
  x -= 2.625 / d1;
  return n1 * x * x + 0.984375;
}

// The CSS keywords as cubic-bezier() control points (CSS Easing Functions Level 1, 3.3.1).
constexpr CubicBezierEasing kCssEase{0.25, 0.1, 0.25, 1.0};
constexpr CubicBezierEasing kCssEaseIn{0.42, 0.0, 1.0, 1.0};
constexpr CubicBezierEasing kCssEaseOut{0.0, 0.0, 0.58, 1.0};
constexpr CubicBezierEasing kCssEaseInOut{0.42, 0.0, 0.58, 1.0};

constexpr std::array<const char*, static_cast<std::size_t>(Ease::Count)> kNames = {
    "linear",       "sineIn",    "sineOut",      "sineInOut",  "quadIn",    "quadOut",      "quadInOut",
    "cubicIn",      "cubicOut",  "cubicInOut",   "quartIn",    "quartOut",  "quartInOut",   "quintIn",
    "quintOut",     "quintInOut", "expoIn",      "expoOut",    "expoInOut", "circIn",       "circOut",
    "circInOut",    "backIn",    "backOut",      "backInOut",  "elasticIn", "elasticOut",   "elasticInOut",
    "bounceIn",     "bounceOut", "bounceInOut",  "cssEase",    "cssEaseIn", "cssEaseOut",   "cssEaseInOut"};

}  // namespace

double solve_monotonic_bezier(double a, double b, double x) noexcept {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  // x(u) = c3 u^3 + c2 u^2 + c1 u in power form.
  const double c1 = 3.0 * a;
  const double c2 = 3.0 * (b - 2.0 * a);
  const double c3 = 1.0 + 3.0 * (a - b);
  double lo = 0.0;
  double hi = 1.0;
  double u = x;
  for (int i = 0; i < 64; ++i) {
    const double f = ((c3 * u + c2) * u + c1) * u - x;
    if (std::abs(f) <= 1e-14) return u;
    if (f > 0.0) hi = u; else lo = u;
    const double df = (3.0 * c3 * u + 2.0 * c2) * u + c1;
    double next = df != 0.0 ? u - f / df : 0.5 * (lo + hi);
    // A Newton step that leaves the bracket (a near-vertical or flat handle) becomes a bisection.
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 1e-15) return next;
    u = next;
  }
  return u;
}

double CubicBezierEasing::solve_u(double x) const noexcept { return solve_monotonic_bezier(x1, x2, x); }

double CubicBezierEasing::operator()(double x) const noexcept {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double u = solve_u(x);
  const double v = 1.0 - u;
  return 3.0 * y1 * u * v * v + 3.0 * y2 * u * u * v + u * u * u;
}

double steps(double x, int n, StepPosition position) noexcept {
  x = std::clamp(x, 0.0, 1.0);
  const int min_n = position == StepPosition::JumpNone ? 2 : 1;
  n = std::max(n, min_n);
  double step = std::floor(x * n);
  if (position == StepPosition::JumpStart || position == StepPosition::JumpBoth) step += 1.0;
  int jumps = n;
  if (position == StepPosition::JumpBoth) jumps = n + 1;
  if (position == StepPosition::JumpNone) jumps = n - 1;
  step = std::min(step, static_cast<double>(jumps));
  return step / jumps;
}

double ease(Ease e, double x) noexcept {
  x = std::clamp(x, 0.0, 1.0);
  switch (e) {
    case Ease::Linear: return x;
    case Ease::SineIn: return 1.0 - std::cos(x * kPi / 2.0);
    case Ease::SineOut: return std::sin(x * kPi / 2.0);
    case Ease::SineInOut: return -(std::cos(kPi * x) - 1.0) / 2.0;
    case Ease::QuadIn: return x * x;
    case Ease::QuadOut: return 1.0 - (1.0 - x) * (1.0 - x);
    case Ease::QuadInOut: return x < 0.5 ? 2.0 * x * x : 1.0 - std::pow(-2.0 * x + 2.0, 2.0) / 2.0;
    case Ease::CubicIn: return x * x * x;
    case Ease::CubicOut: return 1.0 - std::pow(1.0 - x, 3.0);
    case Ease::CubicInOut: return x < 0.5 ? 4.0 * x * x * x : 1.0 - std::pow(-2.0 * x + 2.0, 3.0) / 2.0;
    case Ease::QuartIn: return x * x * x * x;
    case Ease::QuartOut: return 1.0 - std::pow(1.0 - x, 4.0);
    case Ease::QuartInOut: return x < 0.5 ? 8.0 * std::pow(x, 4.0) : 1.0 - std::pow(-2.0 * x + 2.0, 4.0) / 2.0;
    case Ease::QuintIn: return std::pow(x, 5.0);
    case Ease::QuintOut: return 1.0 - std::pow(1.0 - x, 5.0);
    case Ease::QuintInOut: return x < 0.5 ? 16.0 * std::pow(x, 5.0) : 1.0 - std::pow(-2.0 * x + 2.0, 5.0) / 2.0;
    case Ease::ExpoIn: return x == 0.0 ? 0.0 : std::pow(2.0, 10.0 * x - 10.0);
    case Ease::ExpoOut: return x == 1.0 ? 1.0 : 1.0 - std::pow(2.0, -10.0 * x);
    case Ease::ExpoInOut:
      if (x == 0.0 || x == 1.0) return x;
      return x < 0.5 ? std::pow(2.0, 20.0 * x - 10.0) / 2.0 : (2.0 - std::pow(2.0, -20.0 * x + 10.0)) / 2.0;
    case Ease::CircIn: return 1.0 - std::sqrt(1.0 - x * x);
    case Ease::CircOut: return std::sqrt(1.0 - (x - 1.0) * (x - 1.0));
    case Ease::CircInOut:
      return x < 0.5 ? (1.0 - std::sqrt(1.0 - 4.0 * x * x)) / 2.0
                     : (std::sqrt(1.0 - std::pow(-2.0 * x + 2.0, 2.0)) + 1.0) / 2.0;
    case Ease::BackIn: {
      constexpr double c1 = 1.70158;
      return (c1 + 1.0) * x * x * x - c1 * x * x;
    }
    case Ease::BackOut: {
      constexpr double c1 = 1.70158;
      const double y = x - 1.0;
      return 1.0 + (c1 + 1.0) * y * y * y + c1 * y * y;
    }
    case Ease::BackInOut: {
      constexpr double c2 = 1.70158 * 1.525;
      return x < 0.5 ? (std::pow(2.0 * x, 2.0) * ((c2 + 1.0) * 2.0 * x - c2)) / 2.0
                     : (std::pow(2.0 * x - 2.0, 2.0) * ((c2 + 1.0) * (2.0 * x - 2.0) + c2) + 2.0) / 2.0;
    }
    case Ease::ElasticIn: {
      if (x == 0.0 || x == 1.0) return x;
      constexpr double c4 = 2.0 * kPi / 3.0;
      return -std::pow(2.0, 10.0 * x - 10.0) * std::sin((10.0 * x - 10.75) * c4);
    }
    case Ease::ElasticOut: {
      if (x == 0.0 || x == 1.0) return x;
      constexpr double c4 = 2.0 * kPi / 3.0;
      return std::pow(2.0, -10.0 * x) * std::sin((10.0 * x - 0.75) * c4) + 1.0;
    }
    case Ease::ElasticInOut: {
      if (x == 0.0 || x == 1.0) return x;
      constexpr double c5 = 2.0 * kPi / 4.5;
      return x < 0.5 ? -(std::pow(2.0, 20.0 * x - 10.0) * std::sin((20.0 * x - 11.125) * c5)) / 2.0
                     : (std::pow(2.0, -20.0 * x + 10.0) * std::sin((20.0 * x - 11.125) * c5)) / 2.0 + 1.0;
    }
    case Ease::BounceIn: return 1.0 - bounce_out(1.0 - x);
    case Ease::BounceOut: return bounce_out(x);
    case Ease::BounceInOut:
      return x < 0.5 ? (1.0 - bounce_out(1.0 - 2.0 * x)) / 2.0 : (1.0 + bounce_out(2.0 * x - 1.0)) / 2.0;
    case Ease::CssEase: return kCssEase(x);
    case Ease::CssEaseIn: return kCssEaseIn(x);
    case Ease::CssEaseOut: return kCssEaseOut(x);
    case Ease::CssEaseInOut: return kCssEaseInOut(x);
    case Ease::Count: break;
  }
  return x;
}

const char* to_string(Ease e) noexcept {
  const auto i = static_cast<std::size_t>(e);
  return i < kNames.size() ? kNames[i] : "linear";
}

std::optional<Ease> ease_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<Ease>(i);
  }
  return std::nullopt;
}

}  // namespace kinema::anim
