// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The kernels' properties (SPlisHSPlasH's Tests/Kernel): each integrates to 1 over space, is never
// negative, its gradient is the derivative of W, and on a uniform lattice sum W V = 1 and
// sum grad W V = 0. And the lecture's poly6 formula, number for number.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "kinema/sph/kernels.h"

namespace kinema::sph {
namespace {

constexpr double kPi = std::numbers::pi;

// The integral of 4 pi r^2 f(r) over [0, h] by the midpoint rule (no sample at r = 0, where the
// viscosity kernel is infinite).
template <class F>
double radial_integral(float h, F f) {
  constexpr int kSteps = 200000;
  const double dr = static_cast<double>(h) / kSteps;
  double sum = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double r = (k + 0.5) * dr;
    sum += 4.0 * kPi * r * r * static_cast<double>(f(static_cast<float>(r))) * dr;
  }
  return sum;
}

glm::vec3 along_x(float r) { return {r, 0.0F, 0.0F}; }

TEST(Kernels, PolySixIsTheLecturesFormula) {
  // The lecture: W(r, h) = 315 / (64 pi h^9) (h^2 - r^2)^3, 0 <= r <= h.
  for (const double h : {0.1, 0.5, 1.0, 2.0}) {
    const Poly6 w(static_cast<float>(h));
    for (const double q : {0.0, 0.25, 0.5, 0.9}) {
      const double r = q * h;
      const double expected = 315.0 / (64.0 * kPi * std::pow(h, 9)) * std::pow(h * h - r * r, 3);
      EXPECT_NEAR(w.w(along_x(static_cast<float>(r))), expected, 1e-5 * expected) << "h " << h << " r " << r;
    }
    EXPECT_EQ(w.w(along_x(static_cast<float>(h))), 0.0F);
    EXPECT_EQ(w.w(along_x(static_cast<float>(1.5 * h))), 0.0F);
  }
}

TEST(Kernels, EachIntegratesToOne) {
  const float h = 0.04F;
  EXPECT_NEAR(radial_integral(h, [&](float r) { return Poly6(h).w(along_x(r)); }), 1.0, 1e-5);
  EXPECT_NEAR(radial_integral(h, [&](float r) { return Spiky(h).w(along_x(r)); }), 1.0, 1e-5);
  EXPECT_NEAR(radial_integral(h, [&](float r) { return ViscosityKernel(h).w(along_x(r)); }), 1.0, 1e-4);
  EXPECT_NEAR(radial_integral(h, [&](float r) { return CubicSpline(h).w(along_x(r)); }), 1.0, 1e-5);
  EXPECT_NEAR(radial_integral(h, [&](float r) { return WendlandQuinticC2(h).w(along_x(r)); }), 1.0, 1e-5);
}

TEST(Kernels, AreNeverNegativeAndVanishAtTheSupport) {
  const float h = 0.1F;
  for (int k = 1; k <= 1000; ++k) {
    const float r = h * static_cast<float>(k) / 1000.0F;
    const glm::vec3 v = along_x(r);
    EXPECT_GE(Poly6(h).w(v), 0.0F);
    EXPECT_GE(Spiky(h).w(v), 0.0F);
    EXPECT_GE(ViscosityKernel(h).w(v), -1e-3F);  // exactly 0 at r = h, rounding just below
    EXPECT_GE(ViscosityKernel(h).laplacian(v), 0.0F);
    EXPECT_GE(CubicSpline(h).w(v), 0.0F);
    EXPECT_GE(WendlandQuinticC2(h).w(v), 0.0F);
  }
  EXPECT_EQ(CubicSpline(h).w(along_x(h)), 0.0F);
  EXPECT_EQ(WendlandQuinticC2(h).w(along_x(h)), 0.0F);
  EXPECT_EQ(Spiky(h).w(along_x(h)), 0.0F);
}

// grad W against central differences of W, in double around float samples.
template <class K>
void expect_gradient_is_derivative(const K& kernel, float h) {
  const glm::vec3 dirs[] = {{1, 0, 0}, {0.6F, 0.8F, 0}, {0.48F, 0.6F, 0.64F}};
  for (const glm::vec3& d : dirs) {
    for (const float q : {0.1F, 0.3F, 0.45F, 0.55F, 0.7F, 0.9F}) {
      const glm::vec3 r = d * (q * h);
      const float e = 1e-3F * h;
      const glm::vec3 g = kernel.grad(r);
      for (int a = 0; a < 3; ++a) {
        glm::vec3 rp = r, rm = r;
        rp[a] += e;
        rm[a] -= e;
        const double fd = (static_cast<double>(kernel.w(rp)) - kernel.w(rm)) / (2.0 * e);
        const double scale = std::abs(static_cast<double>(kernel.grad(d * (0.5F * h)).x)) + std::abs(fd);
        EXPECT_NEAR(g[a], fd, 2e-3 * scale) << "q " << q << " axis " << a;
      }
    }
  }
}

TEST(Kernels, GradientsAreTheDerivativesOfW) {
  const float h = 0.05F;
  expect_gradient_is_derivative(Poly6(h), h);
  expect_gradient_is_derivative(Spiky(h), h);
  expect_gradient_is_derivative(CubicSpline(h), h);
  expect_gradient_is_derivative(WendlandQuinticC2(h), h);
}

TEST(Kernels, LaplaciansAreTheSecondDerivatives) {
  // For a radial W(r): laplacian = W'' + 2 W' / r, here by differences in double.
  const double h = 0.05;
  const Poly6 p(static_cast<float>(h));
  const ViscosityKernel v(static_cast<float>(h));
  const auto poly6 = [&](double r) { return 315.0 / (64.0 * kPi * std::pow(h, 9)) * std::pow(h * h - r * r, 3); };
  const auto visc = [&](double r) {
    return 15.0 / (2.0 * kPi * h * h * h) * (-r * r * r / (2 * h * h * h) + r * r / (h * h) + h / (2 * r) - 1.0);
  };
  for (const double q : {0.2, 0.4, 0.6, 0.8}) {
    const double r = q * h;
    const double e = 1e-5 * h;
    const auto lap = [&](auto f) {
      const double d1 = (f(r + e) - f(r - e)) / (2 * e);
      const double d2 = (f(r + e) - 2 * f(r) + f(r - e)) / (e * e);
      return d2 + 2 * d1 / r;
    };
    const glm::vec3 rv = along_x(static_cast<float>(r));
    EXPECT_NEAR(p.laplacian(rv), lap(poly6), 1e-3 * std::abs(lap(poly6)) + 1e-3 * std::abs(p.grad_coef * h * h * h * h));
    EXPECT_NEAR(v.laplacian(rv), lap(visc), 2e-3 * std::abs(lap(visc)));
  }
}

// Sums over a cubic lattice of spacing s around a lattice point, for support h = ratio * s.
template <class K>
void expect_lattice_sums(const K& kernel, float s, double w_tolerance) {
  const float h = kernel.h;
  const int reach = static_cast<int>(std::ceil(h / s)) + 1;
  const double volume = static_cast<double>(s) * s * s;
  double sum = 0.0;
  glm::dvec3 grad(0.0);
  for (int i = -reach; i <= reach; ++i) {
    for (int j = -reach; j <= reach; ++j) {
      for (int k = -reach; k <= reach; ++k) {
        const glm::vec3 r(static_cast<float>(i) * s, static_cast<float>(j) * s, static_cast<float>(k) * s);
        sum += static_cast<double>(kernel.w(r)) * volume;
        grad += glm::dvec3(kernel.grad(r)) * volume;
      }
    }
  }
  EXPECT_NEAR(sum, 1.0, w_tolerance) << "h / s = " << h / s;
  const double scale = std::abs(kernel.grad(along_x(0.5F * h)).x) * volume;  // one neighbour's share
  EXPECT_LT(glm::length(grad), 1e-5 * scale) << "h / s = " << h / s;
}

TEST(Kernels, SumToOneAndTheirGradientsToZeroOnALattice) {
  // Kinema's particles: spacing 2r, support 4r (h / s = 2); and a finer sampling (h / s = 3). The
  // lattice sum is a quadrature of the integral, so it is 1 to within the kernel's quadrature error.
  const float s = 0.02F;
  expect_lattice_sums(CubicSpline(2.0F * s), s, 0.02);
  expect_lattice_sums(WendlandQuinticC2(2.0F * s), s, 0.05);
  expect_lattice_sums(Mueller2003Kernel(2.0F * s), s, 0.05);
  expect_lattice_sums(CubicSpline(3.0F * s), s, 0.002);
  expect_lattice_sums(WendlandQuinticC2(3.0F * s), s, 0.01);
  expect_lattice_sums(Mueller2003Kernel(3.0F * s), s, 0.01);
}

TEST(Kernels, AkinciCohesionAndAdhesionFollowTheirPaper) {
  // Akinci, Akinci and Teschner 2013, eqs. 2 and 7, at h = 4 cm.
  const double h = 0.04;
  const AkinciCohesion c(static_cast<float>(h));
  const double coef = 32.0 / (std::numbers::pi * std::pow(h, 9.0));
  // Repelling at the centre, 32 / (pi h^9) (-h^6 / 64) = -1 / (2 pi h^3); zero at the support.
  EXPECT_NEAR(c.c(0.0F), -1.0 / (2.0 * std::numbers::pi * h * h * h), 1e-5 * std::abs(c.c(0.0F)));
  EXPECT_EQ(c.c(static_cast<float>(h)), 0.0F);
  // Both pieces give h^6 / 64 at h / 2: continuous.
  const double mid = coef * std::pow(h, 6.0) / 64.0;
  EXPECT_NEAR(c.c(static_cast<float>(0.5 * h) * (1.0F - 1e-6F)), mid, 1e-4 * mid);
  EXPECT_NEAR(c.c(static_cast<float>(0.5 * h) * (1.0F + 1e-6F)), mid, 1e-4 * mid);
  // The outer piece, (h - r)^3 r^3, at 0.75 h; the inner one changes sign where 2 (1 - q)^3 q^3 = 1/64,
  // q = (1 - sqrt(1 - 4 / 128^(1/3))) / 2 = 0.27290.
  const double r = 0.75 * h;
  EXPECT_NEAR(c.c(static_cast<float>(r)), coef * std::pow(h - r, 3.0) * std::pow(r, 3.0), 1e-5 * mid);
  const double root = 0.5 * (1.0 - std::sqrt(1.0 - 4.0 / std::cbrt(128.0))) * h;
  EXPECT_LT(c.c(static_cast<float>(root * 0.999)), 0.0F);
  EXPECT_GT(c.c(static_cast<float>(root * 1.001)), 0.0F);

  // Adhesion: 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4) on (h/2, h]: zero at both ends, its peak
  // 0.007 / h^3.25 (h / 4)^(1/4) at 3h / 4, nothing inside h / 2.
  const AkinciAdhesion a(static_cast<float>(h));
  const double peak = 0.007 / std::pow(h, 3.25) * std::pow(0.25 * h, 0.25);
  EXPECT_NEAR(a.a(static_cast<float>(0.75 * h)), peak, 1e-5 * peak);
  EXPECT_EQ(a.a(static_cast<float>(0.4 * h)), 0.0F);
  EXPECT_EQ(a.a(static_cast<float>(h)), 0.0F);
  // At 0.6 h: -4 (0.36) h + 3.6 h - 2 h = 0.16 h.
  EXPECT_NEAR(a.a(static_cast<float>(0.6 * h)), 0.007 / std::pow(h, 3.25) * std::pow(0.16 * h, 0.25), 1e-5 * peak);
  EXPECT_LT(a.a(static_cast<float>(0.6 * h)), a.a(static_cast<float>(0.7 * h)));
}

}  // namespace
}  // namespace kinema::sph
