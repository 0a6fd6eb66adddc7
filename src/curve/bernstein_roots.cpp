// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "curve/bernstein_roots.h"

#include <algorithm>
#include <cmath>

namespace kinema::curve::detail {

double de_casteljau_1d(const std::vector<double>& b, double u) {
  std::vector<double> t = b;
  for (std::size_t r = 1; r < t.size(); ++r)
    for (std::size_t i = 0; i + r < t.size(); ++i) t[i] = (1.0 - u) * t[i] + u * t[i + 1];
  return t.empty() ? 0.0 : t[0];
}

namespace {

int sign_changes(const std::vector<double>& b) {
  int changes = 0;
  double last = 0.0;
  for (double v : b) {
    if (v == 0.0) continue;
    if (last != 0.0 && (v > 0.0) != (last > 0.0)) ++changes;
    last = v;
  }
  return changes;
}

// Coefficients of the same polynomial restricted to [0, 0.5] and [0.5, 1] (de Casteljau at 0.5).
void halve(const std::vector<double>& b, std::vector<double>& left, std::vector<double>& right) {
  const std::size_t n = b.size();
  std::vector<double> t = b;
  left.assign(n, 0.0);
  right.assign(n, 0.0);
  left[0] = t[0];
  right[n - 1] = t[n - 1];
  for (std::size_t r = 1; r < n; ++r) {
    for (std::size_t i = 0; i + r < n; ++i) t[i] = 0.5 * (t[i] + t[i + 1]);
    left[r] = t[0];
    right[n - 1 - r] = t[n - 1 - r];
  }
}

void isolate(const std::vector<double>& original, const std::vector<double>& b, double a, double w,
             int depth, std::vector<double>& roots) {
  const int changes = sign_changes(b);
  if (changes == 0) {
    // A coefficient at an end that is exactly zero is a root at that end.
    if (b.front() == 0.0) roots.push_back(a);
    if (b.back() == 0.0) roots.push_back(a + w);
    return;
  }
  if (changes == 1 && b.front() != 0.0 && b.back() != 0.0) {
    // Exactly one root inside: bisection on the original polynomial, to full precision.
    double lo = a, hi = a + w;
    double flo = de_casteljau_1d(original, lo);
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
      const double mid = 0.5 * (lo + hi);
      const double fm = de_casteljau_1d(original, mid);
      if (fm == 0.0) { lo = hi = mid; break; }
      if ((fm > 0.0) == (flo > 0.0)) { lo = mid; flo = fm; } else { hi = mid; }
    }
    roots.push_back(0.5 * (lo + hi));
    return;
  }
  if (depth == 0 || w < 1e-13) {
    // A multiple root (or a cluster): report the point of smallest magnitude.
    roots.push_back(a + 0.5 * w);
    return;
  }
  std::vector<double> left, right;
  halve(b, left, right);
  isolate(original, left, a, 0.5 * w, depth - 1, roots);
  isolate(original, right, a + 0.5 * w, 0.5 * w, depth - 1, roots);
}

}  // namespace

std::vector<double> bernstein_roots(const std::vector<double>& b) {
  std::vector<double> roots;
  if (b.size() < 2) return roots;
  if (std::all_of(b.begin(), b.end(), [](double v) { return v == 0.0; })) return roots;
  isolate(b, b, 0.0, 1.0, 48, roots);
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end(), [](double x, double y) { return std::abs(x - y) < 1e-12; }),
              roots.end());
  return roots;
}

}  // namespace kinema::curve::detail
