// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/integrate.h"

#include "kinema/particles/noise.h"
#include "particles/vectorise.h"

#include <array>
#include <cmath>

namespace kinema::particles {
namespace {

constexpr std::array<const char*, 4> kNames = {"explicitEuler", "semiImplicitEuler", "velocityVerlet", "rk4"};

// The fields' accelerations at x and time t (out of line: they are the heavy, rarer part of a law).
void add_fields(const Forces& f, float x, float y, float z, double t, float& ax, float& ay, float& az) noexcept {
  for (const Vortex& w : f.vortices) {
    float n[3] = {w.axis.x, w.axis.y, w.axis.z};
    const float nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(nl > 0.0F)) continue;
    n[0] /= nl, n[1] /= nl, n[2] /= nl;
    const float ox = x - w.center.x, oy = y - w.center.y, oz = z - w.center.z;
    const float along = ox * n[0] + oy * n[1] + oz * n[2];
    const float rx = ox - along * n[0], ry = oy - along * n[1], rz = oz - along * n[2];
    const float d = std::sqrt(rx * rx + ry * ry + rz * rz);
    if (!(d > 1e-6F)) continue;
    float fade = 1.0F;
    if (w.radius > 0.0F) {
      if (d >= w.radius) continue;
      const float q = 1.0F - (d / w.radius) * (d / w.radius);
      fade = q * q;
    }
    const float inv = fade / d;
    // axis x r is tangential with length d.
    const float tx = n[1] * rz - n[2] * ry, ty = n[2] * rx - n[0] * rz, tz = n[0] * ry - n[1] * rx;
    ax += (w.strength * tx - w.pull * rx) * inv;
    ay += (w.strength * ty - w.pull * ry) * inv;
    az += (w.strength * tz - w.pull * rz) * inv;
  }
  for (const Attractor& p : f.attractors) {
    const float dx = p.center.x - x, dy = p.center.y - y, dz = p.center.z - z;
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (p.radius > 0.0F && d2 > p.radius * p.radius) continue;
    const float s2 = d2 + p.softening * p.softening;
    const float k = p.strength / (s2 * std::sqrt(s2));
    ax += k * dx;
    ay += k * dy;
    az += k * dz;
  }
  const Turbulence& q = f.turbulence;
  if (q.amplitude != 0.0F) {
    const auto tf = static_cast<float>(t);
    const float inv = 1.0F / q.scale;
    const Vec3f c = curl_noise((x - q.scroll.x * tf) * inv, (y - q.scroll.y * tf) * inv, (z - q.scroll.z * tf) * inv);
    ax += q.amplitude * c.x;
    ay += q.amplitude * c.y;
    az += q.amplitude * c.z;
  }
}

// The force law with its cases fixed at compile time, so that the loops below have no branch per
// particle and vectorise when no field (a call into add_fields) is involved. Drag: 0 none, 1 linear
// only (no square root), 2 linear and quadratic.
template <int Drag, bool Fields>
struct Law {
  // Copies of the constants, not a reference to Forces: stores into the columns could alias a
  // reference, which would make the compiler reload them every particle and not vectorise.
  explicit Law(const Forces& forces)
      : f(forces),
        g{forces.gravity.x, forces.gravity.y, forces.gravity.z},
        force{forces.force.x, forces.force.y, forces.force.z},
        wind{forces.wind.x, forces.wind.y, forces.wind.z},
        linear(forces.linear_drag),
        quadratic(forces.quadratic_drag) {}
  const Forces& f;
  float g[3], force[3], wind[3], linear, quadratic;
  // a(x, v, t) for a particle of inverse mass im.
  void operator()(float im, float x, float y, float z, float vx, float vy, float vz, double t, float& ax, float& ay,
                  float& az) const noexcept {
    float fx = force[0], fy = force[1], fz = force[2];
    if constexpr (Drag > 0) {
      const float rx = vx - wind[0], ry = vy - wind[1], rz = vz - wind[2];
      // linear + 0 x sqrt(...) is linear for any finite speed: the square root is only taken when used.
      float k = linear;
      if constexpr (Drag == 2) k = linear + quadratic * std::sqrt(rx * rx + ry * ry + rz * rz);
      fx -= k * rx;
      fy -= k * ry;
      fz -= k * rz;
    }
    ax = g[0] + fx * im;
    ay = g[1] + fy * im;
    az = g[2] + fz * im;
    if constexpr (Fields) add_fields(f, x, y, z, t, ax, ay, az);
    (void)x, (void)y, (void)z, (void)t;
  }
};

template <Integrator I>
KINEMA_WIDE_CLONES void uniform_kernel(float* __restrict p, float* __restrict v, float a, float dt, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (I == Integrator::ExplicitEuler) {
      p[i] += v[i] * dt;
      v[i] += a * dt;
    } else {
      v[i] += a * dt;
      p[i] += v[i] * dt;
    }
  }
}

template <Integrator I>
bool uniform_step(ParticleStore& s, const Forces& forces, float dt, std::size_t begin, std::size_t end) noexcept {
  const bool uniform = forces.linear_drag == 0.0F && forces.quadratic_drag == 0.0F && !forces.has_fields() && forces.force.x == 0.0F &&
                       forces.force.y == 0.0F && forces.force.z == 0.0F;
  if constexpr (I == Integrator::ExplicitEuler || I == Integrator::SemiImplicitEuler) {
    if (uniform) {
      // The same acceleration for every particle (gravity alone): one streaming loop per axis, no
      // mass read, vectorised; the same arithmetic per particle as the general loop below.
      const auto [px, py, pz, vx, vy, vz] = s.kinematics();
      const float g[3] = {forces.gravity.x, forces.gravity.y, forces.gravity.z};
      float* p[3] = {px, py, pz};
      float* v[3] = {vx, vy, vz};
      for (int axis = 0; axis < 3; ++axis) uniform_kernel<I>(p[axis] + begin, v[axis] + begin, g[axis] + 0.0F, dt, end - begin);
      return true;
    }
  }
  return false;
}

// The loop over n particles; restrict on parameters (GCC honours it there, not on locals) lets it
// vectorise without run-time alias checks.
template <Integrator I, int Drag, bool Fields>
KINEMA_WIDE_CLONES void general_kernel(float* __restrict px, float* __restrict py, float* __restrict pz, float* __restrict vx, float* __restrict vy,
                    float* __restrict vz, const float* __restrict mass, const Law<Drag, Fields>& accel, float dt, double t,
                    std::size_t n) noexcept {
  const float h = 0.5F * dt;
  for (std::size_t i = 0; i < n; ++i) {
    const float im = 1.0F / mass[i];
    float ax, ay, az;
    accel(im, px[i], py[i], pz[i], vx[i], vy[i], vz[i], t, ax, ay, az);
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
      px[i] += (vx[i] + ax * h) * dt;
      py[i] += (vy[i] + ay * h) * dt;
      pz[i] += (vz[i] + az * h) * dt;
      // a' at the new position, with the velocity predicted by a full Euler step (Heun's method on
      // v: second order with drag too; a half-step prediction would make it first order).
      float bx, by, bz;
      accel(im, px[i], py[i], pz[i], vx[i] + ax * dt, vy[i] + ay * dt, vz[i] + az * dt, t + dt, bx, by, bz);
      vx[i] += (ax + bx) * h;
      vy[i] += (ay + by) * h;
      vz[i] += (az + bz) * h;
    } else {
      // RK4 on (x, v): x' = v, v' = a(x, v, t); the stages' positions move by the stages' velocities.
      const float x1 = px[i], y1 = py[i], z1 = pz[i];
      const float v1x = vx[i], v1y = vy[i], v1z = vz[i];
      const float a1x = ax, a1y = ay, a1z = az;
      const float v2x = v1x + a1x * h, v2y = v1y + a1y * h, v2z = v1z + a1z * h;
      float a2x, a2y, a2z;
      accel(im, x1 + v1x * h, y1 + v1y * h, z1 + v1z * h, v2x, v2y, v2z, t + h, a2x, a2y, a2z);
      const float v3x = v1x + a2x * h, v3y = v1y + a2y * h, v3z = v1z + a2z * h;
      float a3x, a3y, a3z;
      accel(im, x1 + v2x * h, y1 + v2y * h, z1 + v2z * h, v3x, v3y, v3z, t + h, a3x, a3y, a3z);
      const float v4x = v1x + a3x * dt, v4y = v1y + a3y * dt, v4z = v1z + a3z * dt;
      float a4x, a4y, a4z;
      accel(im, x1 + v3x * dt, y1 + v3y * dt, z1 + v3z * dt, v4x, v4y, v4z, t + dt, a4x, a4y, a4z);
      const float w = dt / 6.0F;
      px[i] += (v1x + 2.0F * v2x + 2.0F * v3x + v4x) * w;
      py[i] += (v1y + 2.0F * v2y + 2.0F * v3y + v4y) * w;
      pz[i] += (v1z + 2.0F * v2z + 2.0F * v3z + v4z) * w;
      vx[i] += (a1x + 2.0F * a2x + 2.0F * a3x + a4x) * w;
      vy[i] += (a1y + 2.0F * a2y + 2.0F * a3y + a4y) * w;
      vz[i] += (a1z + 2.0F * a2z + 2.0F * a3z + a4z) * w;
    }
  }
}

template <Integrator I, int Drag, bool Fields>
void general_step(ParticleStore& s, const Forces& forces, float dt, double t, std::size_t begin, std::size_t end) noexcept {
  const Kinematics k = s.kinematics();
  const Law<Drag, Fields> accel(forces);
  general_kernel<I, Drag, Fields>(k.px + begin, k.py + begin, k.pz + begin, k.vx + begin, k.vy + begin, k.vz + begin,
                                  s.column(Column::Mass).data() + begin, accel, dt, t, end - begin);
}

template <Integrator I>
void step(ParticleStore& s, const Forces& forces, float dt, double t, std::size_t begin, std::size_t end) noexcept {
  if (uniform_step<I>(s, forces, dt, begin, end)) return;
  const int drag = forces.quadratic_drag != 0.0F ? 2 : forces.linear_drag != 0.0F ? 1 : 0;
  if (forces.has_fields()) {
    if (drag == 2) general_step<I, 2, true>(s, forces, dt, t, begin, end);
    else if (drag == 1) general_step<I, 1, true>(s, forces, dt, t, begin, end);
    else general_step<I, 0, true>(s, forces, dt, t, begin, end);
  } else {
    if (drag == 2) general_step<I, 2, false>(s, forces, dt, t, begin, end);
    else if (drag == 1) general_step<I, 1, false>(s, forces, dt, t, begin, end);
    else general_step<I, 0, false>(s, forces, dt, t, begin, end);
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

Vec3f acceleration(const Forces& forces, float inv_mass, const Vec3f& x, const Vec3f& v, double t) noexcept {
  // Drag and fields both on: the same arithmetic as the specialised laws (zero drag adds zero).
  Vec3f a;
  const Law<2, true> law(forces);
  law(inv_mass, x.x, x.y, x.z, v.x, v.y, v.z, t, a.x, a.y, a.z);
  return a;
}

namespace {
void substeps_of_range(ParticleStore& store, const Forces& forces, Integrator integrator, float h, int n, double t,
                       std::size_t begin, std::size_t end) noexcept {
  // Every substep of a range before the next range: the particles do not interact, so this is the
  // same result as substep by substep over all particles, with the range kept in cache.
  for (int k = 0; k < n; ++k) {
    const double tk = t + static_cast<double>(h) * k;
    switch (integrator) {
      case Integrator::ExplicitEuler: step<Integrator::ExplicitEuler>(store, forces, h, tk, begin, end); break;
      case Integrator::SemiImplicitEuler: step<Integrator::SemiImplicitEuler>(store, forces, h, tk, begin, end); break;
      case Integrator::VelocityVerlet: step<Integrator::VelocityVerlet>(store, forces, h, tk, begin, end); break;
      case Integrator::Rk4: step<Integrator::Rk4>(store, forces, h, tk, begin, end); break;
    }
  }
}
}  // namespace

void integrate(ParticleStore& store, const Forces& forces, Integrator integrator, float dt, int substeps,
               TaskSystem* tasks, double t) noexcept {
  const int n = substeps < 1 ? 1 : substeps;
  const float h = dt / static_cast<float>(n);
  if (tasks == nullptr || tasks->thread_count() < 2 || store.size() < 65536) {
    substeps_of_range(store, forces, integrator, h, n, t, 0, store.size());
    return;
  }
  tasks->parallel_for(store.size(), 32768, [&](std::size_t begin, std::size_t end) {
    substeps_of_range(store, forces, integrator, h, n, t, begin, end);
  });
}

void integrate_range(ParticleStore& store, const Forces& forces, Integrator integrator, float dt, int substeps, double t,
                     std::size_t begin, std::size_t end) noexcept {
  const int n = substeps < 1 ? 1 : substeps;
  substeps_of_range(store, forces, integrator, dt / static_cast<float>(n), n, t, begin, end);
}

}  // namespace kinema::particles
