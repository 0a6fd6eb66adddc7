// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Linear interpolation between keys, exactly as the lecture writes it: between (t1, P1) and
// (t2, P2) the value at time t is
//   P = P1 (t2 - t) / (t2 - t1) + P2 (t - t1) / (t2 - t1).
// Example: (0, (2, 4)) and (1, (3, 0)) give (2.6, 1.6) at t = 0.6 (the lecture prints 2.4 for y, an
// arithmetic slip: see docs/curves.md).
#include <span>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/curve/types.h"

namespace kinema::curve {

/// The lecture's formula, for any value type with + and scaling (t1 != t2; any t extrapolates).
template <class V>
constexpr V lerp_keys(double t1, const V& p1, double t2, const V& p2, double t) noexcept {
  return p1 * ((t2 - t) / (t2 - t1)) + p2 * ((t - t1) / (t2 - t1));
}

/// A key: a value at a time.
template <int D>
struct TimedPoint {
  double t = 0.0;      ///< Time of the key, seconds.
  VecN<D> value{0.0};  ///< Value at that time.
};

/// A polyline through timed keys: linear interpolation on each interval, C0 at the keys.
template <int D>
class LinearPath {
 public:
  using Vec = VecN<D>;
  /// The path through these keys (at least two, times strictly increasing, all finite).
  static Result<LinearPath> create(std::vector<TimedPoint<D>> keys);

  [[nodiscard]] Domain domain() const noexcept { return {keys_.front().t, keys_.back().t}; }
  [[nodiscard]] const std::vector<TimedPoint<D>>& keys() const noexcept { return keys_; }
  /// The value at time t; outside the keys the first or last interval is extended (extrapolation).
  [[nodiscard]] Vec evaluate(double t) const noexcept;
  /// d/dt, the constant velocity of the interval that holds t (the later one at a key).
  [[nodiscard]] Vec derivative(double t) const noexcept;

  LinearPath() = default;

 private:
  explicit LinearPath(std::vector<TimedPoint<D>> k) : keys_(std::move(k)) {}
  [[nodiscard]] std::size_t interval(double t) const noexcept;
  std::vector<TimedPoint<D>> keys_;
};

}  // namespace kinema::curve
