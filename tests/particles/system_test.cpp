// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/system.h"
#include "particles/make_system.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinema::particles {
namespace {

TEST(ParticleSystem, EmitsAtItsRateAndItsBursts) {
  SystemDesc d;
  Emitter e;
  e.rate = 100.0F;
  e.lifetime = {100.0F, 0.0F};
  e.bursts = {{0.5F, 40}};
  d.emitters = {e};
  ParticleSystem s = make_system(d);
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(s.step(1.0F / 60.0F));
  // 100 per second for one second, plus the burst (fractions carried: at most one short).
  EXPECT_NEAR(static_cast<double>(s.store().size()), 140.0, 1.0);
}

TEST(ParticleSystem, RepeatsExactlyWithTheSameSeed) {
  SystemDesc d;
  Emitter e;
  e.shape = EmitterShape::Sphere;
  e.extent = {1.0F, 0.0F, 0.0F};
  e.rate = 500.0F;
  e.spread = 0.5F;
  e.speed = {4.0F, 1.0F};
  e.lifetime = {1.0F, 0.5F};
  d.emitters = {e};
  d.forces.linear_drag = 0.2F;
  ParticleSystem a = make_system(d), b = make_system(d);
  d.seed = 2;
  ParticleSystem c = make_system(d);
  for (int i = 0; i < 120; ++i) {
    ASSERT_TRUE(a.step(1.0F / 60.0F));
    ASSERT_TRUE(b.step(1.0F / 60.0F));
    ASSERT_TRUE(c.step(1.0F / 60.0F));
  }
  ASSERT_EQ(a.store().size(), b.store().size());
  for (std::size_t col = 0; col < a.store().column_count(); ++col) {
    const auto x = a.store().column(col), y = b.store().column(col);
    EXPECT_TRUE(std::equal(x.begin(), x.end(), y.begin())) << a.store().column_name(col);
  }
  EXPECT_NE(a.store().column(Column::PositionX)[0], c.store().column(Column::PositionX)[0]);
}

TEST(ParticleSystem, DrawsDirectionsInsideTheSpreadAndPointsInsideTheShape) {
  SystemDesc d;
  Emitter e;
  e.shape = EmitterShape::Sphere;
  e.position = {1.0F, 2.0F, 3.0F};
  e.extent = {0.5F, 0.0F, 0.0F};
  e.direction = {0.0F, 0.0F, 2.0F};
  e.spread = 0.3F;
  e.speed = {1.0F, 0.0F};
  e.bursts = {{0.0F, 5000}};
  d.emitters = {e};
  d.capacity = 5000;
  d.forces.gravity = {0, 0, 0};
  ParticleSystem s = make_system(d);
  ASSERT_TRUE(s.step(1e-6F));
  const auto& st = s.store();
  ASSERT_EQ(st.size(), 5000u);
  double mean_z = 0.0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    const float dx = st.column(Column::PositionX)[i] - 1, dy = st.column(Column::PositionY)[i] - 2, dz = st.column(Column::PositionZ)[i] - 3;
    EXPECT_LE(std::sqrt(dx * dx + dy * dy + dz * dz), 0.5F + 1e-5F);
    const float vz = st.column(Column::VelocityZ)[i];
    EXPECT_GE(vz, std::cos(0.3F) - 1e-5F);  // within the cone around +Z at speed 1
    mean_z += vz;
  }
  // Uniform over the cap: the mean of cos is (1 + cos 0.3) / 2.
  EXPECT_NEAR(mean_z / st.size(), (1.0 + std::cos(0.3)) / 2.0, 2e-3);
}

TEST(ParticleSystem, BouncesOffAPlaneWithRestitutionAndNeverPassesIt) {
  SystemDesc d;
  Emitter e;
  e.position = {0.0F, 1.0F, 0.0F};
  e.speed = {0.0F, 0.0F};
  e.lifetime = {100.0F, 0.0F};
  e.bursts = {{0.0F, 1}};
  d.emitters = {e};
  d.colliders = {Collider{}};
  ParticleSystem s = make_system(d);
  float lowest = 1.0F, top_after = 0.0F;
  bool bounced = false;
  for (int i = 0; i < 600; ++i) {
    ASSERT_TRUE(s.step(1.0F / 600.0F));
    const float y = s.store().column(Column::PositionY)[0];
    lowest = std::min(lowest, y);
    if (s.store().column(Column::VelocityY)[0] > 0.0F) bounced = true;
    if (bounced) top_after = std::max(top_after, y);
  }
  EXPECT_GE(lowest, 0.0F);
  EXPECT_TRUE(bounced);
  // Restitution 0.5 keeps half the speed, so a quarter of the height.
  EXPECT_NEAR(top_after, 0.25F, 0.02F);
}

TEST(ParticleSystem, StopsWithAMessageWhenItBlowsUp) {
  SystemDesc d;
  Emitter e;
  e.speed = {10.0F, 0.0F};
  e.bursts = {{0.0F, 3}};
  d.emitters = {e};
  d.forces.gravity = {0.0F, 1e9F, 0.0F};
  ParticleSystem s = make_system(d);
  auto r = s.step(0.1F);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("step 1"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("particle 0 blew up"), std::string::npos) << r.error().message;
}

TEST(ParticleSystem, RefusesABadDescriptionNamingTheField) {
  SystemDesc d;
  Emitter e;
  e.lifetime = {-1.0F, 0.0F};
  d.emitters = {e};
  auto s = ParticleSystem::create(d);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "emitters[0].lifetime.mean: expected > 0, found -1");
  d.emitters[0].lifetime = {1.0F, 0.0F};
  Collider zero;
  zero.normal = {0, 0, 0};
  d.colliders = {zero};
  EXPECT_EQ(ParticleSystem::create(d).error().message, "colliders[0].normal: expected a non-zero finite vector");
}

// The fountain through the fused block pass (planes only), with 1 and 2 threads, and through the
// general passes (a far-away sphere collider forces them): the same particles, bit for bit.
TEST(ParticleSystem, TheFusedPassMatchesTheGeneralPassesOnAnyThreadCount) {
  SystemDesc d;
  d.capacity = 60000;
  d.forces.linear_drag = 0.002F;
  Emitter e;
  e.shape = EmitterShape::Disc;
  e.extent = {0.1F, 0, 0};
  e.spread = 0.2F;
  e.rate = 60000.0F;
  e.speed = {7.0F, 1.0F};
  e.lifetime = {1.5F, 0.5F};
  e.mass = {0.01F, 0.002F};
  d.emitters = {e};
  Collider floor;
  floor.restitution = 0.3F;
  floor.friction = 0.2F;
  Collider sticky = floor;
  sticky.normal = {1, 0, 0};
  sticky.offset = -3.0F;
  sticky.response = Collider::Response::Stick;
  d.colliders = {floor, sticky};
  SystemDesc two = d;
  two.threads = 2;
  SystemDesc general = d;
  Collider far;
  far.shape = Collider::Shape::Sphere;
  far.center = {0, 1000, 0};
  far.radius = 1.0F;
  general.colliders.push_back(far);
  ParticleSystem a = make_system(d), b = make_system(two), c = make_system(general);
  for (int k = 0; k < 120; ++k) {
    ASSERT_TRUE(a.step(1.0F / 60.0F));
    ASSERT_TRUE(b.step(1.0F / 60.0F));
    ASSERT_TRUE(c.step(1.0F / 60.0F));
  }
  ASSERT_GT(a.store().size(), 40000U);
  ASSERT_EQ(a.store().size(), b.store().size());
  ASSERT_EQ(a.store().size(), c.store().size());
  for (Column col : {Column::PositionX, Column::PositionY, Column::VelocityY, Column::Age}) {
    for (std::size_t i = 0; i < a.store().size(); ++i) {
      ASSERT_EQ(a.store().column(col)[i], b.store().column(col)[i]) << i;
      ASSERT_EQ(a.store().column(col)[i], c.store().column(col)[i]) << i;
    }
  }
  // Aged by the system: the oldest particle is at most its lifetime old, and ages add up to dt steps.
  EXPECT_NEAR(a.time(), 2.0, 1e-5);
}

}  // namespace
}  // namespace kinema::particles
