// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Forces and integrators for point masses: a = F / m.
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "kinema/core/task.h"
#include "kinema/particles/store.h"

namespace kinema::particles {

/// A small 3-vector of floats (the store's precision).
struct Vec3f {
  float x = 0.0F, y = 0.0F, z = 0.0F;
};

/// A swirl around an axis through center. At an offset r from the axis (|r| = d), within radius of it
/// (0: at any distance), a particle is accelerated by strength m/s^2 around the axis (right-handed
/// about axis) and by pull m/s^2 toward it (negative: away), both faded by (1 - (d/radius)^2)^2.
struct Vortex {
  Vec3f center{0.0F, 0.0F, 0.0F};  ///< A point on the axis, m.
  Vec3f axis{0.0F, 1.0F, 0.0F};    ///< Direction of the axis (normalised on use).
  float strength = 1.0F;           ///< Tangential acceleration, m/s^2.
  float pull = 0.0F;               ///< Acceleration toward the axis, m/s^2.
  float radius = 0.0F;             ///< m; 0 means no limit and no fade.
};

/// A point attractor (strength > 0) or repulsor (< 0) with inverse-square falloff, as gravity from a
/// point mass: a = strength (c - x) / (|c - x|^2 + softening^2)^(3/2). strength is G M, m^3/s^2, so a
/// circular orbit of radius R has speed sqrt(strength / R). Particles beyond radius (0: none) feel nothing.
struct Attractor {
  Vec3f center{0.0F, 0.0F, 0.0F};  ///< m.
  float strength = 1.0F;           ///< m^3/s^2.
  float softening = 0.01F;         ///< m, > 0: keeps the pull finite at the centre.
  float radius = 0.0F;             ///< m; 0 means no limit.
};

/// Curl-noise turbulence (see noise.h): a = amplitude curl_noise((x - scroll t) / scale), divergence-free.
struct Turbulence {
  float amplitude = 0.0F;          ///< m/s^2; 0 turns it off.
  float scale = 1.0F;              ///< m: the size of the eddies, > 0.
  Vec3f scroll{0.0F, 0.0F, 0.0F};  ///< m/s: how fast the field drifts (with the wind, say).
};

/// The forces every particle of a system feels. The acceleration of a particle of mass m at x moving
/// at v is a = gravity + (force + drag) / m + the fields' accelerations, with drag = -linear_drag
/// (v - wind) - quadratic_drag |v - wind| (v - wind). Fields are accelerations (the same for every mass).
struct Forces {
  Vec3f gravity{0.0F, -9.81F, 0.0F};  ///< Acceleration, m/s^2 (the same for every mass).
  Vec3f force{0.0F, 0.0F, 0.0F};      ///< A constant force, N.
  float linear_drag = 0.0F;           ///< N per m/s (Stokes drag), >= 0.
  float quadratic_drag = 0.0F;        ///< N per (m/s)^2 (air resistance at speed), >= 0.
  Vec3f wind{0.0F, 0.0F, 0.0F};       ///< The air's velocity, m/s, that drag acts relative to.
  std::vector<Vortex> vortices;
  std::vector<Attractor> attractors;
  Turbulence turbulence;

  /// True when the acceleration depends on position or time (a field), not only on velocity and mass.
  [[nodiscard]] bool has_fields() const noexcept {
    return !vortices.empty() || !attractors.empty() || turbulence.amplitude != 0.0F;
  }
};

/// The acceleration a force law gives one particle: the whole of Forces for a particle of inverse mass
/// inv_mass at (x, v) at time t. Used by every integrator (and by user code that wants the same law).
Vec3f acceleration(const Forces& forces, float inv_mass, const Vec3f& x, const Vec3f& v, double t) noexcept;

/// How positions and velocities advance over a step dt.
enum class Integrator : std::uint8_t {
  /// The lecture's explicit Euler: a(t) = F(t)/m; v(t+1) = v(t) + a(t) dt; x(t+1) = x(t) + v(t) dt
  /// (the position moves by the old velocity). First order.
  ExplicitEuler,
  /// Semi-implicit (symplectic) Euler: v += a dt, then x += v dt with the new velocity. First order,
  /// but keeps orbits and springs from gaining energy.
  SemiImplicitEuler,
  /// Velocity Verlet: x += v dt + a dt^2 / 2; v += (a + a') dt / 2, with a' at the new position (and,
  /// for drag, the velocity predicted by a full Euler step). Second order; exact for constant forces.
  VelocityVerlet,
  /// The classical fourth-order Runge-Kutta method on (x, v).
  Rk4,
};

const char* to_string(Integrator i) noexcept;
std::optional<Integrator> integrator_from_string(std::string_view name) noexcept;

/// Moves every live particle of the store by dt seconds in `substeps` equal steps from time t (ageing
/// is the system's: see ParticleSystem::step); with a task system, in parallel chunks (the same
/// result: particles do not interact here). Forces that couple particles (springs, user forces) go
/// through ParticleSystem instead.
void integrate(ParticleStore& store, const Forces& forces, Integrator integrator, float dt, int substeps = 1,
               TaskSystem* tasks = nullptr, double t = 0.0) noexcept;

/// integrate() for the particles [begin, end) only, on the calling thread (for callers that fuse it
/// with their own passes over a block of particles).
void integrate_range(ParticleStore& store, const Forces& forces, Integrator integrator, float dt, int substeps, double t,
                     std::size_t begin, std::size_t end) noexcept;

}  // namespace kinema::particles
