// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Fixtures shared by the curve tests: the lecture's control points, and numeric checks.
#include <gtest/gtest.h>

#include <vector>

#include "kinema/core/math.h"

namespace kinema::curve::testing {

/// The lecture's Bezier example: p0 = (100, 260), p1 = (160, 85), p2 = (255, 345), p3 = (404, 260).
inline std::vector<Vec2> lecture_bezier_points() { return {{100, 260}, {160, 85}, {255, 345}, {404, 260}}; }

/// A zig-zag of points in 2D used by several spline tests.
inline std::vector<Vec2> zigzag() { return {{0, 0}, {1, 2}, {3, 2.5}, {4, 0.5}, {6, 1}, {7, 3}}; }

/// Central finite difference of f at u.
template <class F>
auto central_difference(const F& f, double u, double h = 1e-6) {
  return (f(u + h) - f(u - h)) / (2.0 * h);
}

template <int D>
void expect_near(const VecN<D>& a, const VecN<D>& b, double tol, const char* what = "") {
  for (int k = 0; k < D; ++k) EXPECT_NEAR(a[k], b[k], tol) << what << " coordinate " << k;
}

}  // namespace kinema::curve::testing
