// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The fluid world: a column at rest holds rest density and hydrostatic pressure; every solver keeps a
// collapsing column inside its tank; runs are the same bits on one and two threads; blow-ups stop
// with the step and the particle; fluid inside an obstacle is left out; boundaries are sampled evenly.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "kinema/sph/fluid.h"

namespace kinema::sph {
namespace {

using particles::Column;

Fluid tank_with_column(FluidDesc d, glm::vec3 tank, glm::vec3 column) {
  auto f = Fluid::create(d);
  EXPECT_TRUE(f.has_value()) << f.error().message;
  BoundaryDesc container;
  container.container = true;
  EXPECT_TRUE(f->add_boundary(box_mesh(glm::vec3(0.0F), tank), container).has_value());
  auto left_out = f->add_block(glm::vec3(0.0F), column);
  EXPECT_TRUE(left_out.has_value());
  EXPECT_EQ(*left_out, 0U);
  return std::move(*f);
}

std::uint32_t outside(const Fluid& f, glm::vec3 tank) {
  const auto& s = f.store();
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const glm::vec3 p(s.column(Column::PositionX)[i], s.column(Column::PositionY)[i], s.column(Column::PositionZ)[i]);
    if (p.x < 0.0F || p.y < 0.0F || p.z < 0.0F || p.x > tank.x || p.y > tank.y || p.z > tank.z) ++n;
  }
  return n;
}

TEST(Fluid, StartsAtRestDensityAgainstTheWalls) {
  // A lattice of spacing 2r filling a closed box, its outer layer a radius from the walls: the
  // boundary particles continue the lattice into the walls (layers at r and 3r behind them, with a
  // fluid particle's volume), so the particles at the faces, edges and corners have the density of
  // those inside, and that is rest density (the lattice's mass gives rho0).
  for (const KernelKind kernel : {KernelKind::CubicSpline, KernelKind::WendlandQuinticC2}) {
    FluidDesc d;
    d.particle_radius = 0.01F;
    d.kernel = kernel;
    d.gravity = glm::vec3(0.0F);
    Fluid f = tank_with_column(d, {0.2F, 0.2F, 0.2F}, {0.2F, 0.2F, 0.2F});
    ASSERT_EQ(f.size(), 1000U);
    const Status ok = f.step();
    ASSERT_TRUE(ok.has_value()) << ok.error().message;
    float lo = 1e9F, hi = 0.0F;
    for (const float rho : f.density()) {
      lo = std::min(lo, rho);
      hi = std::max(hi, rho);
    }
    EXPECT_LT(hi - lo, 0.5F) << to_string(kernel) << ": walls, edges and corners differ from the inside";
    // The lattice's own kernel sum at h = 2 spacings: 1.000 for the cubic spline, 1.034 for Wendland's
    // (within the quadrature tolerances the kernels' lattice test allows, 2% and 5%).
    EXPECT_NEAR(lo, kernel == KernelKind::CubicSpline ? 1000.0F : 1034.0F, 2.0F) << to_string(kernel);
  }
}

TEST(Fluid, AShallowColumnHoldsTheHydrostaticPressure) {
  // 12 layers in a tank 10 particles square, DFSPH: the pressure averaged over the bottom layer and
  // over the steps from 0.4 s to 0.5 s is rho0 g (H - r) (its particles' depth), within 5%, and the
  // column has not compressed (its centre of mass where it started, at H / 2, within 1% of H). With a
  // single Akinci layer and p_b = p_i alone at the walls the bottom pressure came out 1.5 rho0 g H.
  // (Over steps, not at one: a step's pressure includes its correction of the density error, which
  // grows as 1 / dt^2, so a short step landing on a frame reads high.)
  FluidDesc d;
  d.particle_radius = 0.005F;
  d.threads = 2;
  const float s = 2.0F * d.particle_radius, width = 10.0F * s, height = 12.0F * s;
  Fluid f = tank_with_column(d, {width, 2.0F * height, width}, {width, height, width});
  ASSERT_TRUE(f.advance(0.4).has_value());
  const auto& st = f.store();
  double bottom = 0.0, centre = 0.0;
  int count = 0;
  while (f.stats().time < 0.5) {
    ASSERT_TRUE(f.step().has_value());
    for (std::size_t i = 0; i < st.size(); ++i) {
      if (st.column(Column::PositionY)[i] < s) {
        bottom += f.pressure()[i];
        ++count;
      }
    }
  }
  for (std::size_t i = 0; i < st.size(); ++i) centre += st.column(Column::PositionY)[i] / static_cast<double>(st.size());
  ASSERT_GT(count, 80);
  const double expected = 1000.0 * 9.81 * (height - d.particle_radius);
  EXPECT_NEAR(bottom / count / expected, 1.0, 0.05);
  EXPECT_NEAR(centre, 0.5 * height, 0.01 * height);
}

TEST(Fluid, EverySolverKeepsACollapsingColumnInItsTank) {
  const glm::vec3 tank(0.4F, 0.25F, 0.04F);
  for (const Solver solver : {Solver::WcsphMuller2003, Solver::WcsphBecker2007, Solver::DfsphBender2015}) {
    FluidDesc d;
    d.particle_radius = 0.005F;
    d.solver = solver;
    d.threads = 2;
    Fluid f = tank_with_column(d, tank, {0.1F, 0.2F, 0.04F});
    const Status ok = f.advance(0.3);
    ASSERT_TRUE(ok.has_value()) << to_string(solver) << ": " << ok.error().message;
    EXPECT_EQ(outside(f, tank), 0U) << to_string(solver);
    std::printf("%s: max speed %.2f m/s after 0.3 s, %llu steps\n", std::string(to_string(solver)).c_str(), f.stats().max_speed,
                static_cast<unsigned long long>(f.stats().steps));
    float front = 0.0F;
    for (const float x : f.store().column(Column::PositionX)) front = std::max(front, x);
    EXPECT_GT(front, 0.2F) << to_string(solver) << ": the column collapsed";
  }
}

TEST(Fluid, TheMouseDragsTheWaterAlongAndPushesItApart) {
  // A free block in zero gravity, 10 particles a side (r = 5 mm). Dragged at 1 m/s along +x from its
  // centre, the water there moves that way (incompressible, it carries the rest of the block along
  // with it); pushed apart at its top face, the particles under the pointer move away from it.
  FluidDesc d;
  d.particle_radius = 0.005F;
  d.gravity = glm::vec3(0.0F);
  const float side = 0.1F;
  const glm::vec3 centre(0.5F * side);
  const auto mean_velocity_near = [&](const Fluid& f, const glm::vec3& at, float within) {
    const auto& st = f.store();
    glm::vec3 v(0.0F), off(0.0F);
    int n = 0;
    for (std::size_t i = 0; i < st.size(); ++i) {
      const glm::vec3 p(st.column(Column::PositionX)[i], st.column(Column::PositionY)[i], st.column(Column::PositionZ)[i]);
      if (glm::length(p - at) > within) continue;
      const glm::vec3 u(st.column(Column::VelocityX)[i], st.column(Column::VelocityY)[i], st.column(Column::VelocityZ)[i]);
      v += u;
      off += glm::length(p - at) > 1e-6F ? glm::dot(u, glm::normalize(p - at)) : 0.0F;
      ++n;
    }
    return std::pair{v / static_cast<float>(std::max(n, 1)), off.x / static_cast<float>(std::max(n, 1))};
  };
  {
    auto f = Fluid::create(d);
    ASSERT_TRUE(f.has_value());
    ASSERT_TRUE(f->add_block(glm::vec3(0.0F), glm::vec3(side)).has_value());
    f->set_push(centre, 0.03F, 0.0F, glm::vec3(1.0F, 0.0F, 0.0F), 50.0F);
    ASSERT_TRUE(f->advance(0.05).has_value());
    const auto [v, away] = mean_velocity_near(*f, centre + glm::vec3(0.025F, 0.0F, 0.0F), 0.015F);  // moved about 2.5 cm
    EXPECT_GT(v.x, 0.3F);
    EXPECT_LT(std::fabs(v.y) + std::fabs(v.z), 0.2F * v.x);
    // Let go: no more drag; the block coasts.
    f->set_push(centre, 0.0F, 0.0F);
    const float before = f->stats().max_speed;
    ASSERT_TRUE(f->advance(0.02).has_value());
    EXPECT_LE(f->stats().max_speed, before * 1.05F);
  }
  {
    auto f = Fluid::create(d);
    ASSERT_TRUE(f.has_value());
    ASSERT_TRUE(f->add_block(glm::vec3(0.0F), glm::vec3(side)).has_value());
    const glm::vec3 top(0.5F * side, side, 0.5F * side);
    f->set_push(top, 0.03F, 50.0F);
    ASSERT_TRUE(f->advance(0.01).has_value());  // 50 m/s^2 for 10 ms: up to 0.5 m/s, 2.5 mm
    const auto [v, away] = mean_velocity_near(*f, top, 0.03F);
    EXPECT_GT(away, 0.05F) << "mean speed away from the pointer";
    EXPECT_LT(v.y, 0.0F) << "the particles under the pointer are pushed down, into the block";
    // And the pointer's non-finite position is refused (cleared), not kept.
    f->set_push(glm::vec3(std::nanf("")), 0.03F, 50.0F);
    const float before = f->stats().max_speed;
    ASSERT_TRUE(f->advance(0.02).has_value());
    EXPECT_LE(f->stats().max_speed, before * 1.05F);
  }
}

// Both linear solvers: the chunks of the threads' loops must not change any sum's order.
TEST(Fluid, OneAndTwoThreadsGiveTheSameBits) {
  const glm::vec3 tank(0.3F, 0.3F, 0.06F);
  for (const LinearSolver solver : {LinearSolver::ConjugateGradient, LinearSolver::Jacobi}) {
    std::vector<float> x[2];
    for (int t = 0; t < 2; ++t) {
      FluidDesc d;
      d.particle_radius = 0.005F;
      d.linear_solver = solver;
      d.threads = t + 1;
      Fluid f = tank_with_column(d, tank, {0.1F, 0.2F, 0.06F});
      ASSERT_TRUE(f.advance(0.05).has_value());
      const auto px = f.store().column(Column::PositionX);
      x[t].assign(px.begin(), px.end());
    }
    EXPECT_EQ(x[0], x[1]) << to_string(solver);
  }
}

TEST(Fluid, StopsWithTheStepAndParticleWhenItBlowsUp) {
  FluidDesc d;
  d.particle_radius = 0.01F;
  d.max_speed = 0.1F;  // gravity passes it within a few steps
  Fluid f = tank_with_column(d, {0.2F, 0.4F, 0.2F}, {0.2F, 0.2F, 0.2F});
  const Status ok = f.advance(1.0);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().message.find("blew up at step"), std::string::npos) << ok.error().message;
  EXPECT_NE(ok.error().message.find("particle"), std::string::npos);
  EXPECT_NE(ok.error().message.find("maxSpeed"), std::string::npos);
}

TEST(Fluid, LeavesOutFluidPlacedInsideAnObstacle) {
  FluidDesc d;
  d.particle_radius = 0.01F;
  auto f = Fluid::create(d);
  ASSERT_TRUE(f.has_value());
  // An obstacle box [0.1, 0.2]^3 inside a block [0, 0.3]^3: lattice points at 0.01 + 0.02 k, of
  // which 5 per axis fall inside (0.11 .. 0.19).
  ASSERT_TRUE(f->add_boundary(box_mesh(glm::vec3(0.1F), glm::vec3(0.2F))).has_value());
  auto left_out = f->add_block(glm::vec3(0.0F), glm::vec3(0.3F));
  ASSERT_TRUE(left_out.has_value());
  EXPECT_EQ(*left_out, 125U);
  EXPECT_EQ(f->size(), 15U * 15U * 15U - 125U);
}

TEST(Fluid, RefusesBadParametersNamingThem) {
  FluidDesc d;
  d.particle_radius = -1.0F;
  auto f = Fluid::create(d);
  ASSERT_FALSE(f.has_value());
  EXPECT_NE(f.error().message.find("particleRadius"), std::string::npos);
  d = FluidDesc{};
  d.cfl = std::nanf("");
  EXPECT_FALSE(Fluid::create(d).has_value());
  d = FluidDesc{};
  d.min_iterations = 5;
  d.max_iterations = 2;
  EXPECT_FALSE(Fluid::create(d).has_value());
  auto ok = Fluid::create(FluidDesc{});
  ASSERT_TRUE(ok.has_value());
  EXPECT_FALSE(ok->add_block(glm::vec3(1.0F), glm::vec3(0.0F)).has_value());
  EXPECT_FALSE(ok->advance(-1.0).has_value());
  d = FluidDesc{};
  d.capacity = 100;
  auto small = Fluid::create(d);
  ASSERT_TRUE(small.has_value());
  const auto full = small->add_block(glm::vec3(0.0F), glm::vec3(1.0F));
  ASSERT_FALSE(full.has_value());
  EXPECT_NE(full.error().message.find("capacity"), std::string::npos);
}

TEST(SampleSurface, PutsOnePointPerLatticeSiteOfABox) {
  // A unit cube at spacing 0.25: 5 x 5 points per face, edges and corners shared:
  // 6 * 25 - 12 * 5 + 8 = 98.
  const auto points = sample_surface(box_mesh(glm::vec3(0.0F), glm::vec3(1.0F)), 0.25F);
  EXPECT_EQ(points.size(), 98U);
  for (const glm::vec3& p : points) {
    for (int a = 0; a < 3; ++a) {
      const float q = p[a] / 0.25F;
      EXPECT_NEAR(q, std::round(q), 1e-4F);
    }
  }
}

TEST(InsideMesh, TellsInsideFromOutsideOfABox) {
  const TriangleMesh box = box_mesh(glm::vec3(-1.0F), glm::vec3(1.0F));
  EXPECT_TRUE(inside_mesh(box, glm::vec3(0.0F)));
  EXPECT_TRUE(inside_mesh(box, glm::vec3(0.99F, -0.99F, 0.5F)));
  EXPECT_FALSE(inside_mesh(box, glm::vec3(1.01F, 0.0F, 0.0F)));
  EXPECT_FALSE(inside_mesh(box, glm::vec3(5.0F, 5.0F, 5.0F)));
}

// Zero gravity, a cube of water: surface tension pulls it round (its corners in towards the sphere
// of the same volume), and momentum is kept (every pair's force is equal and opposite).
struct Shape {
  float max_distance = 0.0F;  // the farthest particle from the centre of mass, m
  glm::vec3 momentum{0.0F};   // sum of the velocities, m/s
  glm::vec3 centre{0.0F};
};
Shape shape_of(const Fluid& f) {
  const auto& s = f.store();
  const auto x = s.column(Column::PositionX), y = s.column(Column::PositionY), z = s.column(Column::PositionZ);
  const auto vx = s.column(Column::VelocityX), vy = s.column(Column::VelocityY), vz = s.column(Column::VelocityZ);
  Shape out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    out.centre += glm::vec3(x[i], y[i], z[i]);
    out.momentum += glm::vec3(vx[i], vy[i], vz[i]);
  }
  out.centre /= static_cast<float>(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out.max_distance = std::max(out.max_distance, glm::length(glm::vec3(x[i], y[i], z[i]) - out.centre));
  return out;
}

TEST(Fluid, SurfaceTensionPullsAFloatingCubeRound) {
  const float a = 0.024F;  // 12 particles of radius 1 mm a side: a^3 of water
  // The sphere of the same volume, to its outermost particles' centres (a radius in from its surface).
  const float sphere = a * std::cbrt(3.0F / (4.0F * std::numbers::pi_v<float>)) - 0.001F;
  const float cube = std::sqrt(3.0F) * (a - 0.002F) / 2.0F;  // the lattice's corner particles
  for (const float gamma : {0.0F, 1.0F}) {
    SCOPED_TRACE(gamma);
    FluidDesc d;
    d.particle_radius = 0.001F;
    d.gravity = glm::vec3(0.0F);
    d.surface_tension = gamma;
    d.viscosity = 1.0e-5F;
    auto f = Fluid::create(d);
    ASSERT_TRUE(f.has_value()) << f.error().message;
    ASSERT_TRUE(f->add_block(glm::vec3(0.0F), glm::vec3(a)).has_value());
    const Shape start = shape_of(*f);
    EXPECT_NEAR(start.max_distance, cube, 1.0e-5F);
    for (int k = 0; k < 20; ++k) {
      ASSERT_TRUE(f->advance(0.01).has_value());
      const Shape now = shape_of(*f);
      if (gamma == 0.0F) {
        EXPECT_NEAR(now.max_distance, cube, 0.002F * a);  // nothing pulls: the cube keeps its corners
      } else if (k >= 9) {
        // From 0.1 s on, round: within 6% of the sphere (it still rings a little), far from the cube.
        EXPECT_NEAR(now.max_distance / sphere, 1.0F, 0.06F) << "t = " << f->stats().time;
      }
      // Every pair's force is equal and opposite: the centre of mass stays where it was.
      EXPECT_LT(glm::length(now.centre - start.centre), 1.0e-4F * a);
    }
  }
}

// Adhesion wets a wall (Akinci 2013's hydrophilic and hydrophobic walls): a cube of water dropped on
// a floor with surface tension beads up without it and spreads over the whole floor with it.
TEST(Fluid, AdhesionSpreadsADropOverTheFloor) {
  float spread[2] = {};
  for (const int wet : {0, 1}) {
    FluidDesc d;
    d.particle_radius = 0.001F;
    d.surface_tension = 1.0F;
    auto f = Fluid::create(d);
    ASSERT_TRUE(f.has_value());
    BoundaryDesc tank;
    tank.container = true;
    tank.adhesion = wet != 0 ? 10.0F : 0.0F;
    ASSERT_TRUE(f->add_boundary(box_mesh(glm::vec3(0.0F), glm::vec3(0.04F, 0.02F, 0.04F)), tank).has_value());
    ASSERT_TRUE(f->add_block(glm::vec3(0.012F, 0.0F, 0.012F), glm::vec3(0.028F, 0.016F, 0.028F)).has_value());
    ASSERT_TRUE(f->advance(0.5).has_value());
    const Shape sh = shape_of(*f);
    const auto& s = f->store();
    for (std::size_t i = 0; i < s.size(); ++i) {
      spread[wet] = std::max(spread[wet], std::hypot(s.column(Column::PositionX)[i] - sh.centre.x, s.column(Column::PositionZ)[i] - sh.centre.z));
    }
  }
  // The floor's half-diagonal is 28 mm; the cube's footprint 11 mm.
  EXPECT_LT(spread[0], 0.022F);
  EXPECT_GT(spread[1], 0.026F);
}

}  // namespace
}  // namespace kinema::sph
