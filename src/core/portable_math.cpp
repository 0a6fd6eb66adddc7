// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/portable_math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace kinema::portable {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;
// pi / 2 split in two, the first with its low 27 bits zero, so that k * kHalfPiHi is exact for
// |k| < 2^26 (Cody and Waite's reduction).
constexpr double kHalfPiHi = 1.5707963267341256;
constexpr double kHalfPiLo = 6.077100506506192e-11;

// sin and cos of r in [-pi/4, pi/4] by their Taylor series (the first omitted term below 2e-19):
// sin r = r + r^3 (-1/3! + r^2/5! - ...), cos r = 1 - r^2 (1/2! - r^2/4! + ...), by Horner in r^2.
constexpr double kSin[] = {-1.0 / 6.0,           1.0 / 120.0,          -1.0 / 5040.0,
                           1.0 / 362880.0,       -1.0 / 39916800.0,    1.0 / 6227020800.0,
                           -1.0 / 1307674368000.0, 1.0 / 355687428096000.0, -1.0 / 121645100408832000.0};
constexpr double kCos[] = {0.5,                 -1.0 / 24.0,          1.0 / 720.0,
                           -1.0 / 40320.0,      1.0 / 3628800.0,      -1.0 / 479001600.0,
                           1.0 / 87178291200.0, -1.0 / 20922789888000.0, 1.0 / 6402373705728000.0};

template <std::size_t N>
double horner(double x, const double (&c)[N]) {
  double s = 0.0;
  for (std::size_t i = N; i-- > 0;) s = s * x + c[i];
  return s;
}

double sin_series(double r) { return r + r * (r * r) * horner(r * r, kSin); }
double cos_series(double r) { return 1.0 - (r * r) * horner(r * r, kCos); }

// x = k pi/2 + r with |r| <= pi/4 (about; a little more is harmless to the series).
double reduce(double x, long long& k) {
  k = std::llround(x / kHalfPi);
  const auto kd = static_cast<double>(k);
  return (x - kd * kHalfPiHi) - kd * kHalfPiLo;
}

double sin_d(double x) {
  long long k = 0;
  const double r = reduce(x, k);
  switch (k & 3) {
    case 0: return sin_series(r);
    case 1: return cos_series(r);
    case 2: return -sin_series(r);
    default: return -cos_series(r);
  }
}

double cos_d(double x) {
  long long k = 0;
  const double r = reduce(x, k);
  switch (k & 3) {
    case 0: return cos_series(r);
    case 1: return -sin_series(r);
    case 2: return -cos_series(r);
    default: return sin_series(r);
  }
}

// The series' coefficients (-1)^n / (2n + 1), n = 1 to 12.
constexpr std::array<double, 13> kAtanSeries = [] {
  std::array<double, 13> c{};
  for (int n = 1; n <= 12; ++n) c[static_cast<std::size_t>(n)] = (n % 2 == 0 ? 1.0 : -1.0) / (2.0 * n + 1.0);
  return c;
}();

// atan of z in [0, 1]: halved twice by atan(u) = 2 atan(u / (1 + sqrt(1 + u^2))), so that the
// series runs on |u| < 0.2 (terms below 1e-18 after u^25). Below 2^-12 the series' first three
// terms are exact to double precision (the next is under 2^-74 of z), without the halvings: the
// angles IK measures against its goals are there.
double atan_unit(double z) {
  const double z2 = z * z;
  if (z < 0x1p-12) return z + z * z2 * (kAtanSeries[1] + z2 * kAtanSeries[2]);
  double u = z / (1.0 + std::sqrt(1.0 + z2));
  u = u / (1.0 + std::sqrt(1.0 + u * u));
  const double u2 = u * u;
  double s = 0.0;
  for (int n = 12; n >= 1; --n) s = kAtanSeries[static_cast<std::size_t>(n)] + u2 * s;
  return 4.0 * (u + u * u2 * s);
}

double atan2_d(double y, double x) {
  if (x == 0.0 && y == 0.0) return 0.0;
  const double ax = std::abs(x), ay = std::abs(y);
  // The angle of (ax, ay) in [0, pi/2]: from the smaller over the larger.
  double a = ay <= ax ? atan_unit(ay / ax) : kHalfPi - atan_unit(ax / ay);
  if (x < 0.0) a = 2.0 * kHalfPi - a;
  return y < 0.0 ? -a : a;
}

}  // namespace

float sin(float x) noexcept { return static_cast<float>(sin_d(x)); }
float cos(float x) noexcept { return static_cast<float>(cos_d(x)); }
float atan2(float y, float x) noexcept { return static_cast<float>(atan2_d(y, x)); }

float acos(float x) noexcept {
  const double c = x < -1.0F ? -1.0 : x > 1.0F ? 1.0 : static_cast<double>(x);
  return static_cast<float>(atan2_d(std::sqrt((1.0 - c) * (1.0 + c)), c));
}

float exp(float x) noexcept {
  if (x > 88.8F) return HUGE_VALF;
  if (x < -104.0F) return 0.0F;
  constexpr double kLn2Hi = 0.6931471803691238, kLn2Lo = 1.9082149292705877e-10;  // ln 2 split as pi/2 is
  const long long k = std::llround(static_cast<double>(x) / 0.69314718055994530942);
  const auto kd = static_cast<double>(k);
  const double r = (x - kd * kLn2Hi) - kd * kLn2Lo;  // |r| <= ln 2 / 2
  double s = 1.0;
  for (int n = 14; n >= 1; --n) s = 1.0 + s * r / n;  // e^r by Horner on its series
  return static_cast<float>(std::ldexp(s, static_cast<int>(k)));
}

glm::quat angle_axis(float angle, const glm::vec3& axis) noexcept {
  const double half = 0.5 * static_cast<double>(angle);
  const auto s = static_cast<float>(sin_d(half));
  return glm::quat(static_cast<float>(cos_d(half)), axis.x * s, axis.y * s, axis.z * s);
}

glm::quat slerp(const glm::quat& a, const glm::quat& b, float t) noexcept {
  glm::quat c = b;
  float d = glm::dot(a, b);
  if (d < 0.0F) {
    c = -b;
    d = -d;
  }
  if (d > 0.9995F) return glm::normalize(glm::quat(a.w + t * (c.w - a.w), a.x + t * (c.x - a.x), a.y + t * (c.y - a.y), a.z + t * (c.z - a.z)));
  const double theta = atan2_d(std::sqrt(std::max(0.0, 1.0 - static_cast<double>(d) * d)), d);
  const double s = sin_d(theta);
  const auto wa = static_cast<float>(sin_d((1.0 - t) * theta) / s), wb = static_cast<float>(sin_d(t * theta) / s);
  return glm::quat(wa * a.w + wb * c.w, wa * a.x + wb * c.x, wa * a.y + wb * c.y, wa * a.z + wb * c.z);
}

}  // namespace kinema::portable
