// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/integrate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinema::particles {
namespace {

ParticleStore one_particle(float mass, Vec3f x, Vec3f v) {
  ParticleStore s = ParticleStore::create(4).value();
  s.spawn(1);
  s.column(Column::Mass)[0] = mass;
  s.column(Column::PositionX)[0] = x.x;
  s.column(Column::PositionY)[0] = x.y;
  s.column(Column::PositionZ)[0] = x.z;
  s.column(Column::VelocityX)[0] = v.x;
  s.column(Column::VelocityY)[0] = v.y;
  s.column(Column::VelocityZ)[0] = v.z;
  return s;
}

// The lecture: mass 0.1 kg, x(0) = (0, 0), v(0) = (1, 2) m/s, force (0, -10) N, dt = 0.1 s. Explicit
// Euler moves the position by the old velocity: (0.1, 0.2), (0.2, -0.6), (0.3, -2.4).
TEST(ExplicitEuler, ReproducesTheLecturesThreeSteps) {
  ParticleStore s = one_particle(0.1F, {0, 0, 0}, {1, 2, 0});
  Forces f;
  f.gravity = {0, 0, 0};
  f.force = {0, -10, 0};
  const float expected[3][2] = {{0.1F, 0.2F}, {0.2F, -0.6F}, {0.3F, -2.4F}};
  for (int step = 0; step < 3; ++step) {
    integrate(s, f, Integrator::ExplicitEuler, 0.1F);
    EXPECT_NEAR(s.column(Column::PositionX)[0], expected[step][0], 1e-6) << "step " << step + 1;
    EXPECT_NEAR(s.column(Column::PositionY)[0], expected[step][1], 1e-6) << "step " << step + 1;
  }
  EXPECT_EQ(s.column(Column::Age)[0], 0.0F) << "ageing is the system's, not the integrator's";
  // The velocity after three steps: (1, 2 - 3 * 100 * 0.1) = (1, -28).
  EXPECT_NEAR(s.column(Column::VelocityY)[0], -28.0F, 1e-5);
}

// Under a constant acceleration each scheme has a closed form after n steps of dt:
// explicit Euler x0 + v0 t + a dt^2 n (n - 1) / 2, semi-implicit a dt^2 n (n + 1) / 2, Verlet and
// RK4 the exact parabola x0 + v0 t + a t^2 / 2.
TEST(Integrators, FollowTheirClosedFormsUnderGravity) {
  const float dt = 0.05F;
  const int n = 40;
  const double t = dt * n, a = -9.81, v0 = 3.0;
  const struct { Integrator i; double expected; } cases[] = {
      {Integrator::ExplicitEuler, v0 * t + a * dt * dt * n * (n - 1) / 2.0},
      {Integrator::SemiImplicitEuler, v0 * t + a * dt * dt * n * (n + 1) / 2.0},
      {Integrator::VelocityVerlet, v0 * t + a * t * t / 2.0},
      {Integrator::Rk4, v0 * t + a * t * t / 2.0},
  };
  for (const auto& c : cases) {
    ParticleStore s = one_particle(2.0F, {0, 0, 0}, {0, static_cast<float>(v0), 0});
    for (int k = 0; k < n; ++k) integrate(s, Forces{}, c.i, dt);
    EXPECT_NEAR(s.column(Column::PositionY)[0], c.expected, 2e-5) << to_string(c.i);
    EXPECT_NEAR(s.column(Column::VelocityY)[0], v0 + a * t, 2e-5) << to_string(c.i);
  }
}

// With linear drag the exact motion is v(t) = v0 e^(-k t / m) (no gravity): each integrator's error
// shrinks with dt at its order (the lecture's point: a smaller dt is more precise).
TEST(Integrators, ConvergeAtTheirOrderWithDrag) {
  const double k = 1.5, m = 1.0, v0 = 4.0, T = 1.0;
  const double exact = v0 * m / k * (1.0 - std::exp(-k * T / m));
  const auto error = [&](Integrator integrator, int steps) {
    ParticleStore s = one_particle(static_cast<float>(m), {0, 0, 0}, {static_cast<float>(v0), 0, 0});
    Forces f;
    f.gravity = {0, 0, 0};
    f.linear_drag = static_cast<float>(k);
    for (int i = 0; i < steps; ++i) integrate(s, f, integrator, static_cast<float>(T / steps));
    return std::abs(s.column(Column::PositionX)[0] - exact);
  };
  for (Integrator i : {Integrator::ExplicitEuler, Integrator::SemiImplicitEuler}) {
    const double ratio = error(i, 20) / error(i, 40);
    EXPECT_NEAR(ratio, 2.0, 0.25) << to_string(i) << ": first order";
  }
  EXPECT_NEAR(error(Integrator::VelocityVerlet, 10) / error(Integrator::VelocityVerlet, 20), 4.0, 0.6) << "second order";
  EXPECT_LT(error(Integrator::Rk4, 10), 1e-5) << "fourth order: already at float precision";
  EXPECT_GT(error(Integrator::ExplicitEuler, 10), 50 * error(Integrator::Rk4, 10));
}

TEST(Integrators, SubstepsEqualSmallerSteps) {
  ParticleStore a = one_particle(1.0F, {0, 0, 0}, {1, 1, 0});
  ParticleStore b = one_particle(1.0F, {0, 0, 0}, {1, 1, 0});
  integrate(a, Forces{}, Integrator::ExplicitEuler, 0.1F, 4);
  for (int i = 0; i < 4; ++i) integrate(b, Forces{}, Integrator::ExplicitEuler, 0.025F);
  EXPECT_EQ(a.column(Column::PositionY)[0], b.column(Column::PositionY)[0]);
}

TEST(Integrators, NamesRoundTrip) {
  for (Integrator i : {Integrator::ExplicitEuler, Integrator::SemiImplicitEuler, Integrator::VelocityVerlet, Integrator::Rk4}) {
    EXPECT_EQ(integrator_from_string(to_string(i)), i);
  }
}

}  // namespace
}  // namespace kinema::particles
