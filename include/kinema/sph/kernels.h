// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// SPH smoothing kernels in 3D, each with compact support h (the kernel radius: W = 0 for r >= h).
// Every kernel is a small value type built once for an h; its functions take the vector
// r = x_i - x_j (metres) or its squared length and return W (1/m^3), grad W (1/m^4) or the
// Laplacian (1/m^5). All are normalised: the integral of W over space is 1.
//
// Mueller, Charypar and Gross 2003, "Particle-based fluid simulation for interactive applications":
//   poly6 for density (the lecture's W(r, h) = 315 / (64 pi h^9) (h^2 - r^2)^3), the spiky kernel's
//   gradient for pressure (poly6's gradient vanishes at the centre), the viscosity kernel's Laplacian
//   (positive everywhere inside the support).
// Monaghan 1992 / SPlisHSPlasH's convention: the cubic spline with support h (q = r / h).
// Wendland 1995: the C2 quintic, smoother and free of the pairing instability at large h.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

#include <glm/glm.hpp>

namespace kinema::sph {

/// Mueller 2003's poly6 kernel: W = 315 / (64 pi h^9) (h^2 - r^2)^3.
struct Poly6 {
  float h, h2, w_coef, grad_coef;  // grad_coef = -945 / (32 pi h^9), the Laplacian's factor too
  explicit Poly6(float support)
      : h(support),
        h2(support * support),
        w_coef(static_cast<float>(315.0 / (64.0 * std::numbers::pi * pow9(support)))),
        grad_coef(static_cast<float>(-945.0 / (32.0 * std::numbers::pi * pow9(support)))) {}
  /// W for a squared distance r2 (m^2).
  [[nodiscard]] float w_r2(float r2) const noexcept {
    if (r2 >= h2) return 0.0F;
    const float d = h2 - r2;
    return w_coef * d * d * d;
  }
  [[nodiscard]] float w(const glm::vec3& r) const noexcept { return w_r2(glm::dot(r, r)); }
  [[nodiscard]] float w_zero() const noexcept { return w_coef * h2 * h2 * h2; }
  [[nodiscard]] glm::vec3 grad(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2) return glm::vec3(0.0F);
    const float d = h2 - r2;
    return (grad_coef * d * d) * r;
  }
  /// The Laplacian: -945 / (32 pi h^9) (h^2 - r^2)(3 h^2 - 7 r^2).
  [[nodiscard]] float laplacian(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2) return 0.0F;
    return grad_coef * (h2 - r2) * (3.0F * h2 - 7.0F * r2);
  }
  static constexpr double pow9(double x) { return x * x * x * x * x * x * x * x * x; }
};

/// Mueller 2003's spiky kernel (Desbrun and Gascuel 1996): W = 15 / (pi h^6) (h - r)^3. Its gradient
/// does not vanish at the centre, so close particles repel (the pressure force).
struct Spiky {
  float h, h2, w_coef, grad_coef;
  explicit Spiky(float support)
      : h(support),
        h2(support * support),
        w_coef(static_cast<float>(15.0 / (std::numbers::pi * pow6(support)))),
        grad_coef(static_cast<float>(-45.0 / (std::numbers::pi * pow6(support)))) {}
  [[nodiscard]] float w(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2) return 0.0F;
    const float d = h - std::sqrt(r2);
    return w_coef * d * d * d;
  }
  [[nodiscard]] float w_zero() const noexcept { return w_coef * h * h * h; }
  /// -45 / (pi h^6) (h - r)^2 r / |r|; zero at r = 0 (the direction is undefined there).
  [[nodiscard]] glm::vec3 grad(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2 || r2 <= 0.0F) return glm::vec3(0.0F);
    const float len = std::sqrt(r2);
    const float d = h - len;
    return (grad_coef * d * d / len) * r;
  }
  static constexpr double pow6(double x) { return x * x * x * x * x * x; }
};

/// Mueller 2003's viscosity kernel: W = 15 / (2 pi h^3) (-r^3 / (2 h^3) + r^2 / h^2 + h / (2 r) - 1),
/// whose Laplacian 45 / (pi h^6) (h - r) is positive inside the support (viscosity only damps).
struct ViscosityKernel {
  float h, h2, w_coef, lap_coef;
  explicit ViscosityKernel(float support)
      : h(support),
        h2(support * support),
        w_coef(static_cast<float>(15.0 / (2.0 * std::numbers::pi * support * support * support))),
        lap_coef(static_cast<float>(45.0 / (std::numbers::pi * Spiky::pow6(support)))) {}
  /// W (infinite at r = 0, like the paper's kernel; callers use only its Laplacian).
  [[nodiscard]] float w(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2) return 0.0F;
    const float len = std::sqrt(r2);
    const float q = len / h;
    return w_coef * (-0.5F * q * q * q + q * q + 0.5F / q - 1.0F);
  }
  [[nodiscard]] float laplacian(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2) return 0.0F;
    return lap_coef * (h - std::sqrt(r2));
  }
};

/// The cubic B-spline kernel with support h (q = r / h): 8 / (pi h^3) times 6 q^3 - 6 q^2 + 1 for
/// q <= 1/2 and 2 (1 - q)^3 for q <= 1 (Monaghan 1992, in SPlisHSPlasH's normalisation).
struct CubicSpline {
  float h, h2, inv_h, w_coef, grad_coef;
  explicit CubicSpline(float support)
      : h(support),
        h2(support * support),
        inv_h(1.0F / support),
        w_coef(static_cast<float>(8.0 / (std::numbers::pi * support * support * support))),
        grad_coef(static_cast<float>(48.0 / (std::numbers::pi * support * support * support))) {}
  [[nodiscard]] float w_r2(float r2) const noexcept {
    if (r2 >= h2) return 0.0F;
    const float q = std::sqrt(r2) * inv_h;
    if (q <= 0.5F) return w_coef * (6.0F * q * q * q - 6.0F * q * q + 1.0F);
    const float d = 1.0F - q;
    return w_coef * 2.0F * d * d * d;
  }
  [[nodiscard]] float w(const glm::vec3& r) const noexcept { return w_r2(glm::dot(r, r)); }
  [[nodiscard]] float w_zero() const noexcept { return w_coef; }
  [[nodiscard]] glm::vec3 grad(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2 || r2 <= 1.0e-18F) return glm::vec3(0.0F);
    const float len = std::sqrt(r2);
    const float q = len * inv_h;
    const float scale = grad_coef * inv_h / len;  // dq/dr = 1/h, along r / |r|
    if (q <= 0.5F) return (scale * q * (3.0F * q - 2.0F)) * r;
    const float d = 1.0F - q;
    return (-scale * d * d) * r;
  }
};

/// Wendland's C2 quintic with support h (q = r / h): 21 / (2 pi h^3) (1 - q)^4 (1 + 4 q).
struct WendlandQuinticC2 {
  float h, h2, inv_h, w_coef, grad_coef;
  explicit WendlandQuinticC2(float support)
      : h(support),
        h2(support * support),
        inv_h(1.0F / support),
        w_coef(static_cast<float>(21.0 / (2.0 * std::numbers::pi * support * support * support))),
        grad_coef(static_cast<float>(-210.0 / (std::numbers::pi * support * support * support * support * support))) {}
  [[nodiscard]] float w_r2(float r2) const noexcept {
    if (r2 >= h2) return 0.0F;
    const float q = std::sqrt(r2) * inv_h;
    const float d = 1.0F - q;
    const float d2 = d * d;
    return w_coef * d2 * d2 * (1.0F + 4.0F * q);
  }
  [[nodiscard]] float w(const glm::vec3& r) const noexcept { return w_r2(glm::dot(r, r)); }
  [[nodiscard]] float w_zero() const noexcept { return w_coef; }
  /// -210 / (pi h^5) (1 - q)^3 r.
  [[nodiscard]] glm::vec3 grad(const glm::vec3& r) const noexcept {
    const float r2 = glm::dot(r, r);
    if (r2 >= h2) return glm::vec3(0.0F);
    const float d = 1.0F - std::sqrt(r2) * inv_h;
    return (grad_coef * d * d * d) * r;
  }
};

/// Akinci, Akinci and Teschner 2013 ("Versatile surface tension and adhesion for SPH fluids"), eq. 2:
/// the cohesion spline C(r) = 32 / (pi h^9) * ((h - r)^3 r^3, h/2 < r <= h; 2 (h - r)^3 r^3 - h^6 / 64,
/// 0 < r <= h/2), 1/m^3. Attracting (> 0) beyond 0.272 h, repelling nearer (C(0) = -1 / (2 pi h^3)),
/// so particles pulled together keep their distance. Not normalised (it scales a force).
struct AkinciCohesion {
  float h, coef, h6_64;
  explicit AkinciCohesion(float support)
      : h(support), coef(static_cast<float>(32.0 / (std::numbers::pi * Poly6::pow9(support)))), h6_64(static_cast<float>(std::pow(support, 6.0) / 64.0)) {}
  [[nodiscard]] float c(float r) const noexcept {
    if (r >= h || r < 0.0F) return 0.0F;
    const float d = h - r;
    const float t = d * d * d * r * r * r;
    return coef * (2.0F * r > h ? t : 2.0F * t - h6_64);
  }
};

/// Akinci 2013, eq. 7: the adhesion kernel A(r) = 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4) for
/// h/2 < r <= h, else 0 (peak at 3h/4), 1/m^3: fluid drawn towards a wall's boundary particles.
struct AkinciAdhesion {
  float h, coef;
  explicit AkinciAdhesion(float support) : h(support), coef(static_cast<float>(0.007 / std::pow(support, 3.25))) {}
  [[nodiscard]] float a(float r) const noexcept {
    if (r >= h || 2.0F * r <= h) return 0.0F;
    return coef * std::sqrt(std::sqrt(std::max(0.0F, -4.0F * r * r / h + 6.0F * r - 2.0F * h)));
  }
};

/// The kernels a solver can use for density and pressure.
enum class KernelKind : std::uint8_t { CubicSpline, WendlandQuinticC2, Mueller2003 };

/// "cubic", "wendland", "mueller2003" (poly6 density, spiky gradient).
[[nodiscard]] std::string_view to_string(KernelKind kind) noexcept;
[[nodiscard]] bool kernel_from_string(std::string_view name, KernelKind& kind) noexcept;

/// Mueller 2003's pair as one kernel: poly6 for W, the spiky kernel's gradient for grad W.
struct Mueller2003Kernel {
  Poly6 density;
  Spiky pressure;
  float h, h2;
  explicit Mueller2003Kernel(float support) : density(support), pressure(support), h(support), h2(support * support) {}
  [[nodiscard]] float w_r2(float r2) const noexcept { return density.w_r2(r2); }
  [[nodiscard]] float w(const glm::vec3& r) const noexcept { return density.w(r); }
  [[nodiscard]] float w_zero() const noexcept { return density.w_zero(); }
  [[nodiscard]] glm::vec3 grad(const glm::vec3& r) const noexcept { return pressure.grad(r); }
};

}  // namespace kinema::sph
