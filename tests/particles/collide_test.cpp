// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Colliders (swept: no tunnelling), sub-emitters, the rest of the over-life attributes, emitter
// shapes and the depth order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kinema/particles/system.h"
#include "particles/make_system.h"

namespace kinema::particles {
namespace {

Emitter shooter(Vec3f from, Vec3f direction, float speed, int count, float spread = 0.0F) {
  Emitter e;
  e.position = from;
  e.direction = direction;
  e.spread = spread;
  e.speed = {speed, 0.0F};
  e.lifetime = {100.0F, 0.0F};
  e.bursts = {{0.0F, count}};
  return e;
}

std::shared_ptr<const TriangleMesh> square_at_x(float x, float half) {
  auto m = std::make_shared<TriangleMesh>();
  m->positions = {{x, -half, -half}, {x, half, -half}, {x, half, half}, {x, -half, half}};
  m->triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(MeshCollider, StopsParticlesFasterThanTheWallIsThinFromTunnelling) {
  // A zero-thickness wall at x = 1; particles at 600 m/s move 10 m a step.
  SystemDesc d;
  d.forces.gravity = {0, 0, 0};
  d.emitters = {shooter({0, 0, 0}, {1, 0, 0}, 600.0F, 500, 0.6F)};
  Collider wall;
  wall.shape = Collider::Shape::Mesh;
  wall.mesh = square_at_x(1.0F, 100.0F);
  wall.restitution = 1.0F;
  d.colliders = {wall};
  ParticleSystem s = make_system(d);
  ASSERT_TRUE(s.step(1.0F / 60.0F));
  for (std::size_t i = 0; i < s.store().size(); ++i) {
    ASSERT_LT(s.store().column(Column::PositionX)[i], 1.0F) << i;
    EXPECT_LT(s.store().column(Column::VelocityX)[i], 0.0F) << "bounced back";
  }
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(s.step(1.0F / 60.0F));
  for (std::size_t i = 0; i < s.store().size(); ++i) EXPECT_LT(s.store().column(Column::PositionX)[i], 1.0F);
}

TEST(MeshCollider, KillsOrSticksAsAsked) {
  SystemDesc d;
  d.forces.gravity = {0, 0, 0};
  d.emitters = {shooter({0, 0, 0}, {1, 0, 0}, 100.0F, 50, 0.3F)};
  Collider wall;
  wall.shape = Collider::Shape::Mesh;
  wall.mesh = square_at_x(1.0F, 100.0F);
  wall.response = Collider::Response::Kill;
  d.colliders = {wall};
  ParticleSystem killed = make_system(d);
  ASSERT_TRUE(killed.step(0.1F));
  EXPECT_EQ(killed.store().size(), 0U);
  d.colliders[0].response = Collider::Response::Stick;
  ParticleSystem stuck = make_system(d);
  ASSERT_TRUE(stuck.step(0.1F));
  ASSERT_EQ(stuck.store().size(), 50U);
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_NEAR(stuck.store().column(Column::PositionX)[i], 1.0F - 1e-4F, 1e-5F);
    EXPECT_EQ(stuck.store().column(Column::VelocityX)[i], 0.0F);
  }
}

TEST(SphereCollider, BouncesAFastParticleOffItsNearSide) {
  SystemDesc d;
  d.forces.gravity = {0, 0, 0};
  d.emitters = {shooter({0, 0, 0}, {1, 0, 0}, 300.0F, 1)};
  Collider ball;
  ball.shape = Collider::Shape::Sphere;
  ball.center = {5, 0, 0};
  ball.radius = 0.1F;
  ball.restitution = 1.0F;
  d.colliders = {ball};
  ParticleSystem s = make_system(d);
  ASSERT_TRUE(s.step(1.0F / 60.0F));  // 5 m in the step: the path passes through the whole ball
  EXPECT_NEAR(s.store().column(Column::PositionX)[0], 4.9F - 1e-4F, 1e-4F);
  EXPECT_NEAR(s.store().column(Column::VelocityX)[0], -300.0F, 1e-3F);
}

TEST(SphereCollider, AsAContainerKeepsEveryParticleInside) {
  SystemDesc d;
  d.capacity = 2000;
  Emitter e;
  e.shape = EmitterShape::Sphere;
  e.extent = {0.5F, 0, 0};
  e.speed = {20.0F, 5.0F};
  e.spread = 3.14159F;
  e.lifetime = {100.0F, 0.0F};
  e.bursts = {{0.0F, 2000}};
  d.emitters = {e};
  Collider bowl;
  bowl.shape = Collider::Shape::Sphere;
  bowl.radius = 1.0F;
  bowl.inside = true;
  bowl.restitution = 0.8F;
  d.colliders = {bowl};
  ParticleSystem s = make_system(d);
  for (int k = 0; k < 120; ++k) {
    ASSERT_TRUE(s.step(1.0F / 60.0F));
    for (std::size_t i = 0; i < s.store().size(); ++i) {
      const float x = s.store().column(Column::PositionX)[i], y = s.store().column(Column::PositionY)[i];
      const float z = s.store().column(Column::PositionZ)[i];
      ASSERT_LT(x * x + y * y + z * z, 1.0F) << "step " << k << " particle " << i;
    }
  }
}

TEST(BoxCollider, KeepsParticlesOutOfASolidBoxAndInsideAContainer) {
  SystemDesc d;
  d.forces.gravity = {0, 0, 0};
  d.emitters = {shooter({0, 0, 0}, {0, -1, 0}, 400.0F, 20, 0.2F)};
  Collider slab;  // a 2 cm slab 1 m below
  slab.shape = Collider::Shape::Box;
  slab.center = {0, -1, 0};
  slab.half_extent = {10, 0.01F, 10};
  slab.restitution = 0.5F;
  d.colliders = {slab};
  ParticleSystem s = make_system(d);
  ASSERT_TRUE(s.step(1.0F / 60.0F));  // 6.7 m in a step
  for (std::size_t i = 0; i < s.store().size(); ++i) {
    EXPECT_NEAR(s.store().column(Column::PositionY)[i], -0.99F + 1e-4F, 1e-4F);
    EXPECT_GT(s.store().column(Column::VelocityY)[i], 0.0F);
  }
  // A container: gravity and fast random motion, nobody leaves.
  SystemDesc c;
  c.capacity = 1000;
  Emitter e;
  e.shape = EmitterShape::Box;
  e.extent = {0.9F, 0.9F, 0.9F};
  e.speed = {30.0F, 10.0F};
  e.spread = 3.14159F;
  e.lifetime = {100.0F, 0.0F};
  e.bursts = {{0.0F, 1000}};
  c.emitters = {e};
  Collider box;
  box.shape = Collider::Shape::Box;
  box.inside = true;
  c.colliders = {box};
  ParticleSystem t = make_system(c);
  for (int k = 0; k < 120; ++k) {
    ASSERT_TRUE(t.step(1.0F / 60.0F));
    for (Column col : {Column::PositionX, Column::PositionY, Column::PositionZ}) {
      for (float v : t.store().column(col)) ASSERT_LE(std::abs(v), 1.0F);
    }
  }
}

TEST(SubEmitters, BurstWhereTheirParentsDie) {
  // 10 rockets live 0.5 s; each death bursts 20 sparks at rest (speed 0) where the rocket died.
  SystemDesc d;
  d.capacity = 1000;
  d.forces.gravity = {0, 0, 0};
  Emitter rocket = shooter({0, 0, 0}, {0, 1, 0}, 10.0F, 10, 0.5F);
  rocket.lifetime = {0.5F, 0.0F};
  rocket.sub_emitters = {SubEmitter{SubEmitterEvent::Death, {1}, 20, 0.0F}};
  Emitter spark;
  spark.speed = {0.0F, 0.0F};
  spark.lifetime = {10.0F, 0.0F};
  d.emitters = {rocket, spark};
  ParticleSystem s = make_system(d);
  const float dt = 0.05F;
  for (int k = 0; k < 9; ++k) ASSERT_TRUE(s.step(dt));
  EXPECT_EQ(s.store().size(), 10U);  // rockets still flying
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(s.step(dt));
  ASSERT_EQ(s.store().size(), 200U);
  // Every spark is about 5 m (10 m/s for 0.5 s) from the origin, and tagged with emitter 1.
  const auto em = s.store().column(static_cast<std::size_t>(s.emitter_column()));
  for (std::size_t i = 0; i < s.store().size(); ++i) {
    const float x = s.store().column(Column::PositionX)[i], y = s.store().column(Column::PositionY)[i];
    const float z = s.store().column(Column::PositionZ)[i];
    EXPECT_NEAR(std::sqrt(x * x + y * y + z * z), 5.0F, 0.01F);
    EXPECT_EQ(em[i], 1.0F);
  }
}

TEST(SubEmitters, FireOnCollisionAndBirthAndInheritVelocity) {
  SystemDesc d;
  d.capacity = 1000;
  d.forces.gravity = {0, 0, 0};
  Emitter drop = shooter({0, 1, 0}, {0, -1, 0}, 10.0F, 5);
  drop.sub_emitters = {SubEmitter{SubEmitterEvent::Collision, {1}, 3, 0.0F}, SubEmitter{SubEmitterEvent::Birth, {2}, 1, 1.0F}};
  Emitter splash;
  splash.speed = {0.0F, 0.0F};
  splash.lifetime = {10.0F, 0.0F};
  Emitter trail = splash;
  d.emitters = {drop, splash, trail};
  Collider floor;
  floor.restitution = 0.0F;
  floor.response = Collider::Response::Kill;
  d.colliders = {floor};
  ParticleSystem s = make_system(d);
  ASSERT_TRUE(s.step(0.05F));
  // Births: 5 drops and 5 trail particles that inherit the drops' velocity (0, -10, 0).
  ASSERT_EQ(s.store().size(), 10U);
  int trailing = 0;
  for (std::size_t i = 0; i < 10; ++i) trailing += s.store().column(Column::VelocityY)[i] == -10.0F;
  EXPECT_EQ(trailing, 10);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(s.step(0.05F));
  // The drops (and their trail, moving with them) hit the floor at 0.1 s and were killed; 15 splashes.
  std::size_t splashes = 0;
  const auto em = s.store().column(static_cast<std::size_t>(s.emitter_column()));
  for (float e : em) splashes += e == 1.0F;
  EXPECT_EQ(splashes, 15U);
}

TEST(OverLife, ScalesSpeedAndSpinAndStepsTheSpriteSheet) {
  SystemDesc d;
  d.forces.gravity = {0, 0, 0};
  Emitter e = shooter({0, 0, 0}, {1, 0, 0}, 4.0F, 1);
  e.lifetime = {2.0F, 0.0F};
  e.spin = {1.5F, 0.0F};
  e.rotation = {0.25F, 0.0F};
  d.emitters = {e};
  d.over_life.speed.type = anim::ValueType::Float;
  d.over_life.speed.keys.resize(2);
  d.over_life.speed.keys[0].value = {1.0};
  d.over_life.speed.keys[1].time = 1.0;
  d.over_life.speed.keys[1].value = {0.5};
  d.sprite_sheet = {4, 2, 8, 2.0F};
  ParticleSystem s = make_system(d);
  for (int k = 0; k < 45; ++k) ASSERT_TRUE(s.step(0.02F));  // 0.9 s: u = 0.45
  EXPECT_NEAR(s.store().column(Column::VelocityX)[0], 4.0F * (1.0F - 0.5F * 0.45F), 1e-4F);
  EXPECT_NEAR(s.store().column(Column::Rotation)[0], 0.25F + 1.5F * 0.9F, 1e-4F);
  // frame = floor(u x frames x cycles) mod frames = floor(0.45 x 8 x 2) mod 8 = 7; at u = 0.6, 9 mod 8 = 1.
  EXPECT_EQ(s.store().column(static_cast<std::size_t>(s.frame_column()))[0], 7.0F);
  for (int k = 0; k < 15; ++k) ASSERT_TRUE(s.step(0.02F));
  EXPECT_EQ(s.store().column(static_cast<std::size_t>(s.frame_column()))[0], 1.0F);
}

TEST(Emitters, ConesMeshesAndInitialForcesPlaceAndLaunchAsDescribed) {
  SystemDesc d;
  d.capacity = 3000;
  d.forces.gravity = {0, 0, 0};
  Emitter cone;
  cone.shape = EmitterShape::Cone;
  cone.extent = {0.5F, 0, 0};
  cone.spread = 0.4F;
  cone.speed = {1.0F, 0.0F};
  cone.lifetime = {10.0F, 0.0F};
  cone.bursts = {{0.0F, 1000}};
  Emitter sheet;
  sheet.shape = EmitterShape::Mesh;
  auto quad = std::make_shared<TriangleMesh>();
  quad->positions = {{-1, 2, -1}, {1, 2, -1}, {1, 2, 1}, {-1, 2, 1}};
  quad->triangles = {{0, 2, 1}, {0, 3, 2}};  // (b - a) x (c - a) is +y
  sheet.mesh = quad;
  sheet.along_normal = true;
  sheet.speed = {2.0F, 0.0F};
  sheet.lifetime = {10.0F, 0.0F};
  sheet.bursts = {{0.0F, 1000}};
  Emitter kicked;
  kicked.speed = {0.0F, 0.0F};
  kicked.initial_force = {0.0F, 0.0F, 30.0F};
  kicked.initial_force_time = 0.1F;
  kicked.mass = {2.0F, 1.0F};
  kicked.lifetime = {10.0F, 0.0F};
  kicked.bursts = {{0.0F, 1000}};
  d.emitters = {cone, sheet, kicked};
  ParticleSystem s = make_system(d);
  ASSERT_TRUE(s.step(1e-6F));
  const auto& st = s.store();
  for (std::size_t i = 0; i < 1000; ++i) {
    // A ray of the cone: its tilt from the axis grows with its distance from the axis, tan(0.4) at the rim.
    const float x = st.column(Column::PositionX)[i], z = st.column(Column::PositionZ)[i];
    const float r = std::hypot(x, z);
    EXPECT_LE(r, 0.5F + 1e-5F);
    const float vr = (st.column(Column::VelocityX)[i] * x + st.column(Column::VelocityZ)[i] * z) / std::max(r, 1e-9F);
    EXPECT_NEAR(vr / st.column(Column::VelocityY)[i], std::tan(0.4F) * r / 0.5F, 1e-4F);
  }
  for (std::size_t i = 1000; i < 2000; ++i) {
    EXPECT_NEAR(st.column(Column::PositionY)[i], 2.0F, 1e-5F);
    EXPECT_LE(std::abs(st.column(Column::PositionX)[i]), 1.0F);
    EXPECT_NEAR(st.column(Column::VelocityY)[i], 2.0F, 1e-5F);  // along the normal
  }
  for (std::size_t i = 2000; i < 3000; ++i) {
    // v = F t / m
    EXPECT_NEAR(st.column(Column::VelocityZ)[i], 3.0F / st.column(Column::Mass)[i], 1e-4F);
  }
}

TEST(DepthOrder, ListsParticlesFarthestFirst) {
  SystemDesc d;
  d.capacity = 5000;
  Emitter e;
  e.shape = EmitterShape::Box;
  e.extent = {5, 5, 5};
  e.lifetime = {10.0F, 0.0F};
  e.bursts = {{0.0F, 5000}};
  d.emitters = {e};
  ParticleSystem s = make_system(d);
  ASSERT_TRUE(s.step(0.01F));
  std::vector<std::uint32_t> order;
  const Vec3f eye{1, 2, 20}, forward{0, -0.1F, -1};
  s.depth_order(eye, forward, order);
  ASSERT_EQ(order.size(), 5000U);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t i = 0; i < 5000; ++i) ASSERT_EQ(sorted[i], i) << "a permutation";
  const auto depth = [&](std::uint32_t i) {
    return (s.store().column(Column::PositionX)[i] - eye.x) * forward.x + (s.store().column(Column::PositionY)[i] - eye.y) * forward.y +
           (s.store().column(Column::PositionZ)[i] - eye.z) * forward.z;
  };
  for (std::size_t k = 1; k < order.size(); ++k) ASSERT_GE(depth(order[k - 1]), depth(order[k]));
}

}  // namespace
}  // namespace kinema::particles
