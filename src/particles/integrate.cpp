// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/integrate.h"

#include <array>
#include <cmath>

namespace kinema::particles {
namespace {

constexpr std::array<const char*, 4> kNames = {"explicitEuler", "semiImplicitEuler", "velocityVerlet", "rk4"};

struct Acceleration {
  const Forces& f;
  bool drag;
  // a(v) for a particle of inverse mass im; positions do not enter these forces.
  void operator()(float im, float vx, float vy, float vz, float& ax, float& ay, float& az) const noexcept {
    float fx = f.force.x, fy = f.force.y, fz = f.force.z;
    if (drag) {
      const float rx = vx - f.wind.x, ry = vy - f.wind.y, rz = vz - f.wind.z;
      const float k = f.linear_drag + f.quadratic_drag * std::sqrt(rx * rx + ry * ry + rz * rz);
      fx -= k * rx;
      fy -= k * ry;
      fz -= k * rz;
    }
    ax = f.gravity.x + fx * im;
    ay = f.gravity.y + fy * im;
    az = f.gravity.z + fz * im;
  }
};

template <Integrator I>
void step(ParticleStore& s, const Forces& forces, float dt, std::size_t begin, std::size_t end) noexcept {
  float* px = s.column(Column::PositionX).data();
  float* py = s.column(Column::PositionY).data();
  float* pz = s.column(Column::PositionZ).data();
  float* vx = s.column(Column::VelocityX).data();
  float* vy = s.column(Column::VelocityY).data();
  float* vz = s.column(Column::VelocityZ).data();
  float* age = s.column(Column::Age).data();
  const float* mass = s.column(Column::Mass).data();
  const Acceleration accel{forces, forces.linear_drag != 0.0F || forces.quadratic_drag != 0.0F};
  const bool uniform = !accel.drag && forces.force.x == 0.0F && forces.force.y == 0.0F && forces.force.z == 0.0F;
  if constexpr (I == Integrator::ExplicitEuler || I == Integrator::SemiImplicitEuler) {
    if (uniform) {
      // The same acceleration for every particle (gravity alone): one streaming loop per axis, no
      // mass read, vectorised; the same arithmetic per particle as the general loop below.
      const float g[3] = {forces.gravity.x, forces.gravity.y, forces.gravity.z};
      float* p[3] = {px, py, pz};
      float* v[3] = {vx, vy, vz};
      for (int axis = 0; axis < 3; ++axis) {
        float* __restrict pa = p[axis];
        float* __restrict va = v[axis];
        const float a = g[axis] + 0.0F;
        for (std::size_t i = begin; i < end; ++i) {
          if constexpr (I == Integrator::ExplicitEuler) {
            pa[i] += va[i] * dt;
            va[i] += a * dt;
          } else {
            va[i] += a * dt;
            pa[i] += va[i] * dt;
          }
        }
      }
      for (std::size_t i = begin; i < end; ++i) age[i] += dt;
      return;
    }
  }
  for (std::size_t i = begin; i < end; ++i) {
    const float im = 1.0F / mass[i];
    float ax, ay, az;
    accel(im, vx[i], vy[i], vz[i], ax, ay, az);
    if constexpr (I == Integrator::ExplicitEuler) {
      px[i] += vx[i] * dt;
      py[i] += vy[i] * dt;
      pz[i] += vz[i] * dt;
      vx[i] += ax * dt;
      vy[i] += ay * dt;
      vz[i] += az * dt;
    } else if constexpr (I == Integrator::SemiImplicitEuler) {
      vx[i] += ax * dt;
      vy[i] += ay * dt;
      vz[i] += az * dt;
      px[i] += vx[i] * dt;
      py[i] += vy[i] * dt;
      pz[i] += vz[i] * dt;
    } else if constexpr (I == Integrator::VelocityVerlet) {
      const float h = 0.5F * dt;
      px[i] += (vx[i] + ax * h) * dt;
      py[i] += (vy[i] + ay * h) * dt;
      pz[i] += (vz[i] + az * h) * dt;
      // a' at the new position, with the velocity predicted by a full Euler step (Heun's method on
      // v: second order with drag too; a half-step prediction would make it first order).
      float bx, by, bz;
      accel(im, vx[i] + ax * dt, vy[i] + ay * dt, vz[i] + az * dt, bx, by, bz);
      vx[i] += (ax + bx) * h;
      vy[i] += (ay + by) * h;
      vz[i] += (az + bz) * h;
    } else {
      // RK4 on (x, v): the forces depend on v only, so x's slopes are the stage velocities.
      const float h = 0.5F * dt;
      const float v1x = vx[i], v1y = vy[i], v1z = vz[i];
      const float a1x = ax, a1y = ay, a1z = az;
      const float v2x = v1x + a1x * h, v2y = v1y + a1y * h, v2z = v1z + a1z * h;
      float a2x, a2y, a2z;
      accel(im, v2x, v2y, v2z, a2x, a2y, a2z);
      const float v3x = v1x + a2x * h, v3y = v1y + a2y * h, v3z = v1z + a2z * h;
      float a3x, a3y, a3z;
      accel(im, v3x, v3y, v3z, a3x, a3y, a3z);
      const float v4x = v1x + a3x * dt, v4y = v1y + a3y * dt, v4z = v1z + a3z * dt;
      float a4x, a4y, a4z;
      accel(im, v4x, v4y, v4z, a4x, a4y, a4z);
      const float w = dt / 6.0F;
      px[i] += (v1x + 2.0F * v2x + 2.0F * v3x + v4x) * w;
      py[i] += (v1y + 2.0F * v2y + 2.0F * v3y + v4y) * w;
      pz[i] += (v1z + 2.0F * v2z + 2.0F * v3z + v4z) * w;
      vx[i] += (a1x + 2.0F * a2x + 2.0F * a3x + a4x) * w;
      vy[i] += (a1y + 2.0F * a2y + 2.0F * a3y + a4y) * w;
      vz[i] += (a1z + 2.0F * a2z + 2.0F * a3z + a4z) * w;
    }
    age[i] += dt;
  }
}

}  // namespace

const char* to_string(Integrator i) noexcept { return kNames[static_cast<std::size_t>(i)]; }

std::optional<Integrator> integrator_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<Integrator>(i);
  }
  return std::nullopt;
}

namespace {
void integrate_range(ParticleStore& store, const Forces& forces, Integrator integrator, float h, int n, std::size_t begin,
                     std::size_t end) noexcept {
  // Every substep of a range before the next range: the particles do not interact, so this is the
  // same result as substep by substep over all particles, with the range kept in cache.
  for (int k = 0; k < n; ++k) {
    switch (integrator) {
      case Integrator::ExplicitEuler: step<Integrator::ExplicitEuler>(store, forces, h, begin, end); break;
      case Integrator::SemiImplicitEuler: step<Integrator::SemiImplicitEuler>(store, forces, h, begin, end); break;
      case Integrator::VelocityVerlet: step<Integrator::VelocityVerlet>(store, forces, h, begin, end); break;
      case Integrator::Rk4: step<Integrator::Rk4>(store, forces, h, begin, end); break;
    }
  }
}
}  // namespace

void integrate(ParticleStore& store, const Forces& forces, Integrator integrator, float dt, int substeps,
               TaskSystem* tasks) noexcept {
  const int n = substeps < 1 ? 1 : substeps;
  const float h = dt / static_cast<float>(n);
  if (tasks == nullptr || tasks->thread_count() < 2 || store.size() < 65536) {
    integrate_range(store, forces, integrator, h, n, 0, store.size());
    return;
  }
  tasks->parallel_for(store.size(), 32768, [&](std::size_t begin, std::size_t end) {
    integrate_range(store, forces, integrator, h, n, begin, end);
  });
}

}  // namespace kinema::particles
