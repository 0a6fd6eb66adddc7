// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Checks shared by the builders of every curve type.
#include <cmath>
#include <span>
#include <string>

#include "kinema/core/result.h"
#include "kinema/curve/types.h"

namespace kinema::curve::detail {

template <int D>
Status check_finite(std::span<const VecN<D>> points, const char* what) {
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < D; ++k)
      if (!std::isfinite(points[i][k]))
        return fail(std::string(what) + " " + std::to_string(i) + " has a coordinate that is not a finite number");
  return {};
}

inline Status check_count(std::size_t have, std::size_t need, const char* what, const char* curve) {
  if (have < need)
    return fail(std::string(curve) + " needs at least " + std::to_string(need) + " " + what + ", got " +
                std::to_string(have));
  return {};
}

}  // namespace kinema::curve::detail
