// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Real roots in [0, 1] of a 1D polynomial given by its Bernstein coefficients, by recursive
// subdivision (the convex-hull property: no sign change among the coefficients, no root) and, once
// an interval holds exactly one sign change, by safeguarded bisection on the polynomial itself.
#include <vector>

namespace kinema::curve::detail {

/// Value at u of the 1D Bernstein polynomial with coefficients b (de Casteljau).
double de_casteljau_1d(const std::vector<double>& b, double u);

/// Roots of the Bernstein polynomial b on [0, 1], sorted, each listed once.
std::vector<double> bernstein_roots(const std::vector<double>& b);

}  // namespace kinema::curve::detail
