// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/springs.h"

#include <cmath>

namespace kinema::particles {
namespace {

enum Scratch { kX0 = 0, kV0 = 3, kSumX = 6, kSumV = 9, kA = 12, kColumns = 15 };

float distance(const ParticleStore& s, std::uint32_t a, std::uint32_t b) {
  const float dx = s.column(Column::PositionX)[b] - s.column(Column::PositionX)[a];
  const float dy = s.column(Column::PositionY)[b] - s.column(Column::PositionY)[a];
  const float dz = s.column(Column::PositionZ)[b] - s.column(Column::PositionZ)[a];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void place(ParticleStore& s, std::size_t i, const Vec3f& p, float mass, float size, const Vec3f& color) {
  s.column(Column::PositionX)[i] = p.x;
  s.column(Column::PositionY)[i] = p.y;
  s.column(Column::PositionZ)[i] = p.z;
  s.column(Column::Mass)[i] = mass;
  s.column(Column::Size)[i] = size;
  s.column(Column::ColorR)[i] = color.x;
  s.column(Column::ColorG)[i] = color.y;
  s.column(Column::ColorB)[i] = color.z;
}

}  // namespace

std::size_t SpringNetwork::particle_count(std::span<const Rope> ropes, std::span<const Cloth> cloths) noexcept {
  std::size_t n = 0;
  for (const Rope& r : ropes) n += static_cast<std::size_t>(std::max(0, r.segments)) + 1;
  for (const Cloth& c : cloths) n += static_cast<std::size_t>(std::max(0, c.columns)) * static_cast<std::size_t>(std::max(0, c.rows));
  return n;
}

Result<SpringNetwork> SpringNetwork::build(std::span<const Rope> ropes, std::span<const Cloth> cloths, ParticleStore& store) {
  if (store.size() != 0) return fail("springs: the ropes and cloths must be placed in an empty store");
  const std::size_t need = particle_count(ropes, cloths);
  if (need > store.capacity()) {
    return fail("capacity: the ropes and cloths need " + std::to_string(need) + " particles, the capacity is " +
                std::to_string(store.capacity()));
  }
  SpringNetwork net;
  const auto link = [&](std::size_t a, std::size_t b, float k, float c) {
    if (k <= 0.0F) return;
    const auto ia = static_cast<std::uint32_t>(a), ib = static_cast<std::uint32_t>(b);
    net.springs.push_back({ia, ib, distance(store, ia, ib), k, c});
  };
  for (const Rope& r : ropes) {
    const auto n = static_cast<std::size_t>(r.segments) + 1;
    const std::size_t first = store.spawn(n).first;
    for (std::size_t k = 0; k < n; ++k) {
      const float s = static_cast<float>(k) / static_cast<float>(r.segments);
      const Vec3f p{r.start.x + (r.end.x - r.start.x) * s, r.start.y + (r.end.y - r.start.y) * s, r.start.z + (r.end.z - r.start.z) * s};
      place(store, first + k, p, r.mass / static_cast<float>(n), r.size, r.color);
    }
    for (std::size_t k = 0; k + 1 < n; ++k) link(first + k, first + k + 1, r.stiffness, r.damping);
    for (std::size_t k = 0; k + 2 < n; ++k) link(first + k, first + k + 2, r.bend, r.damping);
    if (r.pin_start) net.pinned.push_back(static_cast<std::uint32_t>(first));
    if (r.pin_end) net.pinned.push_back(static_cast<std::uint32_t>(first + n - 1));
  }
  for (const Cloth& c : cloths) {
    const auto cols = static_cast<std::size_t>(c.columns), rows = static_cast<std::size_t>(c.rows);
    const std::size_t first = store.spawn(cols * rows).first;
    const auto at = [&](std::size_t i, std::size_t j) { return first + j * cols + i; };
    for (std::size_t j = 0; j < rows; ++j) {
      for (std::size_t i = 0; i < cols; ++i) {
        const float s = static_cast<float>(i) / static_cast<float>(cols - 1), t = static_cast<float>(j) / static_cast<float>(rows - 1);
        const Vec3f p{c.origin.x + c.u_edge.x * s + c.v_edge.x * t, c.origin.y + c.u_edge.y * s + c.v_edge.y * t,
                      c.origin.z + c.u_edge.z * s + c.v_edge.z * t};
        place(store, at(i, j), p, c.mass / static_cast<float>(cols * rows), c.size, c.color);
      }
    }
    for (std::size_t j = 0; j < rows; ++j) {
      for (std::size_t i = 0; i < cols; ++i) {
        if (i + 1 < cols) link(at(i, j), at(i + 1, j), c.structural, c.damping);
        if (j + 1 < rows) link(at(i, j), at(i, j + 1), c.structural, c.damping);
        if (i + 1 < cols && j + 1 < rows) {
          link(at(i, j), at(i + 1, j + 1), c.shear, c.damping);
          link(at(i + 1, j), at(i, j + 1), c.shear, c.damping);
        }
        if (i + 2 < cols) link(at(i, j), at(i + 2, j), c.bend, c.damping);
        if (j + 2 < rows) link(at(i, j), at(i, j + 2), c.bend, c.damping);
      }
    }
    if (c.pin == Cloth::Pin::Edge) {
      for (std::size_t i = 0; i < cols; ++i) net.pinned.push_back(static_cast<std::uint32_t>(at(i, 0)));
    } else if (c.pin == Cloth::Pin::Corners) {
      net.pinned.push_back(static_cast<std::uint32_t>(at(0, 0)));
      net.pinned.push_back(static_cast<std::uint32_t>(at(cols - 1, 0)));
    }
  }
  net.particles = store.size();
  return net;
}

CoupledIntegrator::CoupledIntegrator(std::size_t capacity) : scratch_(capacity * kColumns), capacity_(capacity) {}

void CoupledIntegrator::evaluate(const ParticleStore& store, const Forces& forces, const SpringNetwork& network,
                                 std::span<const UserForce> user, double t) {
  const std::size_t n = store.size();
  const float* px = store.column(Column::PositionX).data();
  const float* py = store.column(Column::PositionY).data();
  const float* pz = store.column(Column::PositionZ).data();
  const float* vx = store.column(Column::VelocityX).data();
  const float* vy = store.column(Column::VelocityY).data();
  const float* vz = store.column(Column::VelocityZ).data();
  const float* mass = store.column(Column::Mass).data();
  float* ax = column(kA);
  float* ay = column(kA + 1);
  float* az = column(kA + 2);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f a = acceleration(forces, 1.0F / mass[i], {px[i], py[i], pz[i]}, {vx[i], vy[i], vz[i]}, t);
    ax[i] = a.x;
    ay[i] = a.y;
    az[i] = a.z;
  }
  for (const Spring& s : network.springs) {
    const float dx = px[s.b] - px[s.a], dy = py[s.b] - py[s.a], dz = pz[s.b] - pz[s.a];
    const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (!(len > 0.0F)) continue;
    const float ux = dx / len, uy = dy / len, uz = dz / len;
    const float closing = (vx[s.b] - vx[s.a]) * ux + (vy[s.b] - vy[s.a]) * uy + (vz[s.b] - vz[s.a]) * uz;
    const float f = s.stiffness * (len - s.rest) + s.damping * closing;
    const float fa = f / mass[s.a], fb = f / mass[s.b];
    ax[s.a] += fa * ux;
    ay[s.a] += fa * uy;
    az[s.a] += fa * uz;
    ax[s.b] -= fb * ux;
    ay[s.b] -= fb * uy;
    az[s.b] -= fb * uz;
  }
  if (!user.empty()) {
    const ForceState state{store.column(Column::PositionX), store.column(Column::PositionY), store.column(Column::PositionZ),
                           store.column(Column::VelocityX), store.column(Column::VelocityY), store.column(Column::VelocityZ),
                           store.column(Column::Mass),      t,
                           {ax, n},                         {ay, n},
                           {az, n}};
    for (const UserForce& force : user) force(state);
  }
  for (std::uint32_t p : network.pinned) {
    if (p < n) ax[p] = ay[p] = az[p] = 0.0F;
  }
}

void CoupledIntegrator::step(ParticleStore& store, const Forces& forces, const SpringNetwork& network, std::span<const UserForce> user,
                             Integrator integrator, float dt_total, int substeps, double t0) {
  if (capacity_ < store.capacity()) {
    scratch_.assign(store.capacity() * kColumns, 0.0F);
    capacity_ = store.capacity();
  }
  const std::size_t n = store.size();
  float* x[3] = {store.column(Column::PositionX).data(), store.column(Column::PositionY).data(), store.column(Column::PositionZ).data()};
  float* v[3] = {store.column(Column::VelocityX).data(), store.column(Column::VelocityY).data(), store.column(Column::VelocityZ).data()};
  const int steps = substeps < 1 ? 1 : substeps;
  const float dt = dt_total / static_cast<float>(steps), h = 0.5F * dt;
  for (int k = 0; k < steps; ++k) {
    const double t = t0 + static_cast<double>(dt) * k;
    evaluate(store, forces, network, user, t);
    switch (integrator) {
      case Integrator::ExplicitEuler:
        for (int c = 0; c < 3; ++c) {
          const float* a = column(kA + c);
          for (std::size_t i = 0; i < n; ++i) {
            x[c][i] += v[c][i] * dt;
            v[c][i] += a[i] * dt;
          }
        }
        break;
      case Integrator::SemiImplicitEuler:
        for (int c = 0; c < 3; ++c) {
          const float* a = column(kA + c);
          for (std::size_t i = 0; i < n; ++i) {
            v[c][i] += a[i] * dt;
            x[c][i] += v[c][i] * dt;
          }
        }
        break;
      case Integrator::VelocityVerlet:
        // x += v dt + a dt^2/2; then a' at the new position with the Euler-predicted velocity, as the
        // per-particle path does; v = v0 + (a + a') dt / 2.
        for (int c = 0; c < 3; ++c) {
          const float* a = column(kA + c);
          float* v0 = column(kV0 + c);
          float* a0 = column(kSumV + c);
          for (std::size_t i = 0; i < n; ++i) {
            x[c][i] += (v[c][i] + a[i] * h) * dt;
            v0[i] = v[c][i];
            a0[i] = a[i];
            v[c][i] += a[i] * dt;
          }
        }
        evaluate(store, forces, network, user, t + dt);
        for (int c = 0; c < 3; ++c) {
          const float* a = column(kA + c);
          const float* v0 = column(kV0 + c);
          const float* a0 = column(kSumV + c);
          for (std::size_t i = 0; i < n; ++i) v[c][i] = v0[i] + (a0[i] + a[i]) * h;
        }
        break;
      case Integrator::Rk4: {
        // The store holds each stage's state; x0, v0 and the weighted sums of the slopes are scratch.
        for (int c = 0; c < 3; ++c) {
          const float* a = column(kA + c);
          float *x0 = column(kX0 + c), *v0 = column(kV0 + c), *sx = column(kSumX + c), *sv = column(kSumV + c);
          for (std::size_t i = 0; i < n; ++i) {
            x0[i] = x[c][i];
            v0[i] = v[c][i];
            sx[i] = v[c][i];
            sv[i] = a[i];
            x[c][i] = x0[i] + v0[i] * h;
            v[c][i] = v0[i] + a[i] * h;
          }
        }
        for (int stage = 2; stage <= 4; ++stage) {
          evaluate(store, forces, network, user, t + (stage == 4 ? dt : h));
          const float weight = stage == 4 ? 1.0F : 2.0F;
          const float next = stage == 3 ? dt : h;  // the step to the next stage's state
          for (int c = 0; c < 3; ++c) {
            const float* a = column(kA + c);
            float *x0 = column(kX0 + c), *v0 = column(kV0 + c), *sx = column(kSumX + c), *sv = column(kSumV + c);
            for (std::size_t i = 0; i < n; ++i) {
              sx[i] += weight * v[c][i];
              sv[i] += weight * a[i];
              if (stage < 4) {
                x[c][i] = x0[i] + v[c][i] * next;
                v[c][i] = v0[i] + a[i] * next;
              } else {
                x[c][i] = x0[i] + sx[i] * (dt / 6.0F);
                v[c][i] = v0[i] + sv[i] * (dt / 6.0F);
              }
            }
          }
        }
        break;
      }
    }
  }
}

}  // namespace kinema::particles
