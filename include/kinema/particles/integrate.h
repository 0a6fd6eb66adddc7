// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Forces and integrators for point masses: a = F / m.
#include <cstdint>
#include <optional>
#include <string_view>

#include "kinema/core/task.h"
#include "kinema/particles/store.h"

namespace kinema::particles {

/// A small 3-vector of floats (the store's precision).
struct Vec3f {
  float x = 0.0F, y = 0.0F, z = 0.0F;
};

/// The forces every particle of a system feels. The acceleration of a particle of mass m moving at v
/// is a = gravity + (force + drag) / m with drag = -linear_drag (v - wind) - quadratic_drag |v - wind| (v - wind).
struct Forces {
  Vec3f gravity{0.0F, -9.81F, 0.0F};  ///< Acceleration, m/s^2 (the same for every mass).
  Vec3f force{0.0F, 0.0F, 0.0F};      ///< A constant force, N.
  float linear_drag = 0.0F;           ///< N per m/s (Stokes drag), >= 0.
  float quadratic_drag = 0.0F;        ///< N per (m/s)^2 (air resistance at speed), >= 0.
  Vec3f wind{0.0F, 0.0F, 0.0F};       ///< The air's velocity, m/s, that drag acts relative to.
};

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

/// Advances every live particle of the store by dt seconds in `substeps` equal steps, and ages it;
/// with a task system, in parallel chunks (the same result: particles do not interact here).
void integrate(ParticleStore& store, const Forces& forces, Integrator integrator, float dt, int substeps = 1,
               TaskSystem* tasks = nullptr) noexcept;

}  // namespace kinema::particles
