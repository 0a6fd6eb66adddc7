// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Vocabulary shared by every curve: the parameter interval, and the bounding box.
#include "kinema/core/math.h"

namespace kinema::curve {

using kinema::VecN;

/// A closed parameter interval [begin, end] over which a curve is defined.
struct Domain {
  double begin = 0.0;  ///< First valid parameter.
  double end = 1.0;    ///< Last valid parameter (>= begin).
  [[nodiscard]] bool contains(double u) const noexcept { return u >= begin && u <= end; }
  [[nodiscard]] double length() const noexcept { return end - begin; }
  /// The parameter a fraction f in [0, 1] of the way along the interval.
  [[nodiscard]] double at_fraction(double f) const noexcept { return begin + (end - begin) * f; }
};

/// An axis-aligned box, in the curve's own units.
template <int D>
struct Box {
  VecN<D> min{0.0};  ///< Smallest coordinate on each axis.
  VecN<D> max{0.0};  ///< Largest coordinate on each axis.
};

/// The result of a closest-point query.
template <int D>
struct ClosestPoint {
  double u = 0.0;      ///< Parameter of the closest point.
  VecN<D> point{0.0};  ///< The closest point on the curve.
  double distance = 0.0;
};

}  // namespace kinema::curve
