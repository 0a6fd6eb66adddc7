// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/curve/linear.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinema/core/format.h"

namespace kinema::curve {

template <int D>
Result<LinearPath<D>> LinearPath<D>::create(std::vector<TimedPoint<D>> keys) {
  if (keys.size() < 2) return fail("linear interpolation needs at least 2 keys, got " + std::to_string(keys.size()));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!std::isfinite(keys[i].t)) return fail("key " + std::to_string(i) + " has a time that is not a finite number");
    for (int k = 0; k < D; ++k)
      if (!std::isfinite(keys[i].value[k]))
        return fail("key " + std::to_string(i) + " has a coordinate that is not a finite number");
    if (i > 0 && !(keys[i].t > keys[i - 1].t))
      return fail("key times must increase: key " + std::to_string(i) + " (t = " + to_text(keys[i].t) +
                  ") is not after key " + std::to_string(i - 1) + " (t = " + to_text(keys[i - 1].t) + ")");
  }
  return LinearPath(std::move(keys));
}

template <int D>
std::size_t LinearPath<D>::interval(double t) const noexcept {
  const auto it = std::upper_bound(keys_.begin(), keys_.end(), t,
                                   [](double x, const TimedPoint<D>& k) { return x < k.t; });
  const auto i = std::distance(keys_.begin(), it) - 1;
  return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(keys_.size()) - 2));
}

template <int D>
typename LinearPath<D>::Vec LinearPath<D>::evaluate(double t) const noexcept {
  const std::size_t i = interval(t);
  const auto& a = keys_[i];
  const auto& b = keys_[i + 1];
  return lerp_keys(a.t, a.value, b.t, b.value, t);
}

template <int D>
typename LinearPath<D>::Vec LinearPath<D>::derivative(double t) const noexcept {
  const std::size_t i = interval(t);
  return (keys_[i + 1].value - keys_[i].value) / (keys_[i + 1].t - keys_[i].t);
}

template class LinearPath<1>;
template class LinearPath<2>;
template class LinearPath<3>;

}  // namespace kinema::curve
