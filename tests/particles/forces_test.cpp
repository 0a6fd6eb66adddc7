// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Force fields, curl noise, springs and user forces, against closed-form physics: Kepler's circular
// orbit, the harmonic oscillator's cosine and each integrator's order, Hooke's law for a hanging rope.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kinema/particles/noise.h"
#include "kinema/particles/system.h"

namespace kinema::particles {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(GradientNoise, ItsGradientIsTheNoisesSlope) {
  const float h = 1e-3F;
  for (float x = -3.1F; x < 3.0F; x += 0.731F) {
    for (float y = -2.3F; y < 2.5F; y += 0.917F) {
      const float z = 0.37F * x - 0.21F * y;
      float g[3], unused[3];
      gradient_noise(x, y, z, g);
      const float dx = (gradient_noise(x + h, y, z, unused) - gradient_noise(x - h, y, z, unused)) / (2 * h);
      const float dy = (gradient_noise(x, y + h, z, unused) - gradient_noise(x, y - h, z, unused)) / (2 * h);
      const float dz = (gradient_noise(x, y, z + h, unused) - gradient_noise(x, y, z - h, unused)) / (2 * h);
      EXPECT_NEAR(g[0], dx, 2e-2F);
      EXPECT_NEAR(g[1], dy, 2e-2F);
      EXPECT_NEAR(g[2], dz, 2e-2F);
    }
  }
}

TEST(CurlNoise, IsDivergenceFree) {
  // The divergence by central differences is at the level of the differencing error, while the
  // field's own derivatives are of order 1.
  const float h = 1e-3F;
  double worst = 0.0, slope = 0.0;
  for (float x = -2.0F; x < 2.0F; x += 0.53F) {
    for (float y = -2.0F; y < 2.0F; y += 0.61F) {
      const float z = 0.5F * x + 0.3F * y + 0.1F;
      const float ddx = (curl_noise(x + h, y, z).x - curl_noise(x - h, y, z).x) / (2 * h);
      const float ddy = (curl_noise(x, y + h, z).y - curl_noise(x, y - h, z).y) / (2 * h);
      const float ddz = (curl_noise(x, y, z + h).z - curl_noise(x, y, z - h).z) / (2 * h);
      worst = std::max(worst, static_cast<double>(std::abs(ddx + ddy + ddz)));
      slope = std::max({slope, static_cast<double>(std::abs(ddx)), static_cast<double>(std::abs(ddy))});
    }
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(slope, 0.5);
}

TEST(Vortex, SwirlsRightHandedAroundItsAxisAndPullsInward) {
  Forces f;
  f.gravity = {0, 0, 0};
  f.vortices = {Vortex{{0, 5, 0}, {0, 2, 0}, 2.0F, 1.0F, 0.0F}};
  // At (1, 0, 0): the axis (y) cross the offset (x) is -z.
  Vec3f a = acceleration(f, 1.0F, {1, 0, 0}, {0, 0, 0}, 0.0);
  EXPECT_NEAR(a.x, -1.0F, 1e-6F);
  EXPECT_NEAR(a.y, 0.0F, 1e-6F);
  EXPECT_NEAR(a.z, -2.0F, 1e-6F);
  // Faded by (1 - (d / radius)^2)^2 inside the radius, nothing outside.
  f.vortices[0].radius = 1.0F;
  f.vortices[0].pull = 0.0F;
  a = acceleration(f, 1.0F, {0, 0, 0.5F}, {0, 0, 0}, 0.0);
  EXPECT_NEAR(a.x, 2.0F * 0.5625F, 1e-6F);  // y cross z = +x
  a = acceleration(f, 1.0F, {0, 0, 1.5F}, {0, 0, 0}, 0.0);
  EXPECT_EQ(a.x, 0.0F);
}

// A circular orbit about a point attractor: speed sqrt(GM / R), period 2 pi sqrt(R^3 / GM).
double orbit_radius_error(Integrator integrator, int steps_per_orbit, double* return_error) {
  ParticleStore s = ParticleStore::create(1).value();
  s.spawn(1);
  s.column(Column::PositionX)[0] = 1.0F;
  s.column(Column::VelocityZ)[0] = 1.0F;  // GM = 1, R = 1
  Forces f;
  f.gravity = {0, 0, 0};
  f.attractors = {Attractor{{0, 0, 0}, 1.0F, 1e-4F, 0.0F}};
  const float dt = static_cast<float>(2 * kPi / steps_per_orbit);
  double worst = 0.0;
  for (int k = 0; k < steps_per_orbit; ++k) {
    integrate(s, f, integrator, dt);
    const double x = s.column(Column::PositionX)[0], z = s.column(Column::PositionZ)[0];
    worst = std::max(worst, std::abs(std::hypot(x, z) - 1.0));
  }
  *return_error = std::hypot(s.column(Column::PositionX)[0] - 1.0, static_cast<double>(s.column(Column::PositionZ)[0]));
  return worst;
}

TEST(Attractor, HoldsAKeplerOrbitWithTheHigherOrderIntegrators) {
  double back = 0.0;
  EXPECT_LT(orbit_radius_error(Integrator::Rk4, 200, &back), 1e-4);
  EXPECT_LT(back, 1e-3);  // back where it started after one period
  EXPECT_LT(orbit_radius_error(Integrator::VelocityVerlet, 200, &back), 1e-3);
  EXPECT_LT(orbit_radius_error(Integrator::SemiImplicitEuler, 200, &back), 0.05);
  // The lecture's explicit Euler gains energy every step: the orbit spirals out.
  EXPECT_GT(orbit_radius_error(Integrator::ExplicitEuler, 200, &back), 0.15);
}

// One spring from a pinned particle to a free one of mass m: x(t) = rest + A cos(sqrt(k / m) t).
double oscillator_error(Integrator integrator, int steps) {
  SystemDesc d;
  d.capacity = 2;
  d.forces.gravity = {0, 0, 0};
  d.integrator = integrator;
  Rope r;
  r.start = {-1, 0, 0};  // the free end at the origin, where floats are finest
  r.end = {0, 0, 0};
  r.segments = 1;
  r.mass = 2.0F;  // 1 kg per particle
  r.stiffness = 100.0F;
  r.damping = 0.0F;
  d.ropes = {r};
  auto s = ParticleSystem::create(d).value();
  s.store().column(Column::PositionX)[1] = 0.1F;
  const double T = 1.0, omega = 10.0;
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(s.step(static_cast<float>(T / steps)));
  EXPECT_EQ(s.store().column(Column::PositionX)[0], -1.0F) << "the pinned end stays";
  return std::abs(s.store().column(Column::PositionX)[1] - 0.1 * std::cos(omega * T));
}

TEST(Springs, OscillateAsTheClosedFormWithEachIntegratorsOrder) {
  const auto order = [](Integrator i, int steps) { return std::log2(oscillator_error(i, steps) / oscillator_error(i, 2 * steps)); };
  EXPECT_NEAR(order(Integrator::ExplicitEuler, 400), 1.0, 0.25);
  EXPECT_NEAR(order(Integrator::SemiImplicitEuler, 400), 1.0, 0.35);
  EXPECT_NEAR(order(Integrator::VelocityVerlet, 200), 2.0, 0.25);
  EXPECT_NEAR(order(Integrator::Rk4, 50), 4.0, 0.5);  // coarser steps are not yet asymptotic; finer ones reach float rounding
  EXPECT_LT(oscillator_error(Integrator::Rk4, 50), 1e-4);
}

TEST(Springs, AHangingRopeStretchesAsHookesLawSays) {
  // Segment j from the top carries the weight of the particles below it: its length is
  // rest + (n - j) m g / k at rest (n particles of mass m; j = 1 .. n - 1).
  SystemDesc d;
  d.capacity = 11;
  d.integrator = Integrator::SemiImplicitEuler;
  d.substeps = 8;
  d.forces.linear_drag = 0.05F;  // settles it
  Rope r;
  r.start = {0, 0, 0};
  r.end = {0, -1, 0};
  r.segments = 10;
  r.mass = 1.1F;  // 0.1 kg per particle
  r.stiffness = 500.0F;
  r.damping = 0.5F;
  d.ropes = {r};
  auto s = ParticleSystem::create(d).value();
  for (int k = 0; k < 1200; ++k) ASSERT_TRUE(s.step(1.0F / 60.0F));
  const auto y = s.store().column(Column::PositionY);
  for (int j = 1; j <= 10; ++j) {
    const double stretch = 0.1 + (11 - j) * 0.1 * 9.81 / 500.0;
    EXPECT_NEAR(y[j - 1] - y[j], stretch, 2e-4) << "segment " << j;
  }
}

TEST(Cloth, HasItsStructuralShearAndBendSpringsAndKeepsItsPinsWhileItFalls) {
  SystemDesc d;
  d.capacity = 400;
  d.integrator = Integrator::VelocityVerlet;
  d.substeps = 24;  // the stiffest mode, about 2200 rad/s, needs dt below 2 / 2200 s
  Cloth c;
  c.columns = 12;
  c.rows = 10;
  d.cloths = {c};
  auto s = ParticleSystem::create(d).value();
  const int n = 12, m = 10;
  EXPECT_EQ(s.springs().springs.size(), static_cast<std::size_t>((n - 1) * m + n * (m - 1) + 2 * (n - 1) * (m - 1) + (n - 2) * m + n * (m - 2)));
  EXPECT_EQ(s.store().size(), 120U);
  for (int k = 0; k < 120; ++k) ASSERT_TRUE(s.step(1.0F / 60.0F));
  const auto x = s.store().column(Column::PositionX);
  const auto y = s.store().column(Column::PositionY);
  EXPECT_EQ(x[0], -1.0F);
  EXPECT_EQ(y[0], 2.0F);
  EXPECT_EQ(x[11], 1.0F);
  EXPECT_EQ(y[11], 2.0F);
  // The free far edge has swung down below the pins; no spring is torn (stretched past 1.5x).
  EXPECT_LT(y[119], 1.0F);
  for (const Spring& sp : s.springs().springs) {
    const float dx = x[sp.b] - x[sp.a], dy = y[sp.b] - y[sp.a];
    const float dz = s.store().column(Column::PositionZ)[sp.b] - s.store().column(Column::PositionZ)[sp.a];
    EXPECT_LT(std::sqrt(dx * dx + dy * dy + dz * dz), 1.5F * sp.rest);
  }
}

TEST(UserForce, IsAddedAtEveryStageLikeABuiltInForce) {
  // A user force that is gravity again: the same motion as gravity built in (RK4 uses all stages).
  SystemDesc a, b;
  Emitter e;
  e.speed = {3.0F, 0.0F};
  e.direction = {1, 1, 0};
  e.lifetime = {10.0F, 0.0F};
  e.bursts = {{0.0F, 1}};
  a.emitters = b.emitters = {e};
  a.integrator = b.integrator = Integrator::Rk4;
  a.forces.gravity = {0, -19.62F, 0};
  b.user_forces = {[](const ForceState& s) {
    for (float& ay : s.ay) ay -= 9.81F;
  }};
  auto sa = ParticleSystem::create(a).value();
  auto sb = ParticleSystem::create(b).value();
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(sa.step(1.0F / 30.0F));
    ASSERT_TRUE(sb.step(1.0F / 30.0F));
  }
  EXPECT_NEAR(sa.store().column(Column::PositionY)[0], sb.store().column(Column::PositionY)[0], 1e-5F);
  EXPECT_NEAR(sa.store().column(Column::VelocityY)[0], sb.store().column(Column::VelocityY)[0], 1e-5F);
  // One second of 2 g from rest vertically: y = v0 t - g t^2 (RK4 is exact for constant forces).
  EXPECT_NEAR(sb.store().column(Column::PositionY)[0], 3.0 / std::sqrt(2.0) - 9.81, 1e-4);
}

TEST(Turbulence, StirsParticlesWithoutChangingTheirMeanSpeedMuchFromTheField) {
  // Particles at rest in a turbulent field pick up speeds of order amplitude x time, in every direction.
  SystemDesc d;
  d.forces.gravity = {0, 0, 0};
  d.forces.turbulence = {2.0F, 0.5F, {1.0F, 0.0F, 0.0F}};
  Emitter e;
  e.shape = EmitterShape::Box;
  e.extent = {2, 2, 2};
  e.speed = {0.0F, 0.0F};
  e.lifetime = {10.0F, 0.0F};
  e.bursts = {{0.0F, 2000}};
  d.emitters = {e};
  d.capacity = 2000;
  auto s = ParticleSystem::create(d).value();
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(s.step(1.0F / 60.0F));
  double mean[3] = {0, 0, 0}, rms = 0.0;
  const Column v[3] = {Column::VelocityX, Column::VelocityY, Column::VelocityZ};
  for (std::size_t i = 0; i < s.store().size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      mean[c] += s.store().column(v[c])[i];
      rms += std::pow(s.store().column(v[c])[i], 2);
    }
  }
  rms = std::sqrt(rms / s.store().size());
  EXPECT_GT(rms, 0.3);  // stirred
  EXPECT_LT(rms, 3.0);
  for (double m : mean) EXPECT_LT(std::abs(m / s.store().size()), 0.25 * rms);  // no net drift
}

}  // namespace
}  // namespace kinema::particles
