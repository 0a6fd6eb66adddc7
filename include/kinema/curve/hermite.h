// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The cubic Hermite segment: end points p0, p1 and end tangents m0, m1 (dc/du at u = 0 and 1),
//   c(u) = h00(u) p0 + h10(u) m0 + h01(u) p1 + h11(u) m1,   u in [0, 1],
// with h00 = 2u^3 - 3u^2 + 1, h10 = u^3 - 2u^2 + u, h01 = -2u^3 + 3u^2, h11 = u^3 - u^2.
#include <array>

#include "kinema/curve/bezier.h"

namespace kinema::curve {

/// The four Hermite basis functions {h00, h10, h01, h11} at u.
constexpr std::array<double, 4> hermite_basis(double u) noexcept {
  const double u2 = u * u, u3 = u2 * u;
  return {2.0 * u3 - 3.0 * u2 + 1.0, u3 - 2.0 * u2 + u, -2.0 * u3 + 3.0 * u2, u3 - u2};
}

template <int D>
struct HermiteSegment {
  using Vec = VecN<D>;
  Vec p0{0.0};  ///< Start point.
  Vec m0{0.0};  ///< Tangent dc/du at the start.
  Vec p1{0.0};  ///< End point.
  Vec m1{0.0};  ///< Tangent dc/du at the end.

  [[nodiscard]] Domain domain() const noexcept { return {0.0, 1.0}; }
  /// The point at u, from the basis functions.
  [[nodiscard]] Vec evaluate(double u) const noexcept {
    const auto h = hermite_basis(u);
    return h[0] * p0 + h[1] * m0 + h[2] * p1 + h[3] * m1;
  }
  [[nodiscard]] Vec derivative(double u) const noexcept {
    const double u2 = u * u;
    return (6.0 * u2 - 6.0 * u) * p0 + (3.0 * u2 - 4.0 * u + 1.0) * m0 + (-6.0 * u2 + 6.0 * u) * p1 +
           (3.0 * u2 - 2.0 * u) * m1;
  }
  [[nodiscard]] Vec second_derivative(double u) const noexcept {
    return (12.0 * u - 6.0) * p0 + (6.0 * u - 4.0) * m0 + (-12.0 * u + 6.0) * p1 + (6.0 * u - 2.0) * m1;
  }
};

}  // namespace kinema::curve
