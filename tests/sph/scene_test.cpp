// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Fluid scenes: every shipped scene reads and builds with nothing left out; inlets pour the lattice
// they describe; bad fields are named by their JSON path; frames are laid out as PLY and VTK say.
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "kinema/sph/scene.h"

namespace kinema::sph {
namespace {

using particles::Column;

TEST(FluidScene, EveryShippedSceneBuildsWithItsFluidInPlace) {
  for (const char* name : {"fluid-dam-break", "fluid-double-dam-break", "fluid-drop-into-pool", "fluid-pour-over-obstacle", "fluid-droplet"}) {
    auto scene = read_fluid_scene_file(std::string(KINEMA_SOURCE_DIR "/scenes/") + name + ".json");
    ASSERT_TRUE(scene.has_value()) << name << ": " << scene.error().message;
    auto run = FluidRun::create(*scene);
    ASSERT_TRUE(run.has_value()) << name << ": " << run.error().message;
    EXPECT_EQ(run->left_out(), 0U) << name;
    ASSERT_TRUE(run->frame().has_value()) << name;
  }
  // The dam break is Martin and Moyce's column, a = 0.1 m wide and 2a high, on the 2r lattice.
  auto dam = read_fluid_scene_file(KINEMA_SOURCE_DIR "/scenes/fluid-dam-break.json");
  ASSERT_TRUE(dam.has_value());
  const FluidBlock& column = dam->blocks.at(0);
  EXPECT_FLOAT_EQ(column.max.x - column.min.x, 0.1F);
  EXPECT_FLOAT_EQ(column.max.y - column.min.y, 0.2F);
  auto run = FluidRun::create(*dam);
  ASSERT_TRUE(run.has_value());
  EXPECT_EQ(run->fluid().size(), 20U * 40U * 10U);
}

TEST(FluidScene, NoParticleLeavesItsTankOrEntersTheObstacle) {
  // The first frames of every shipped scene (the columns have started to fall and spread, the pour
  // has reached the sphere): every particle inside the tank, none inside the sphere. The whole runs
  // are checked by the validation program (docs/sph.md).
  for (const char* name : {"fluid-dam-break", "fluid-double-dam-break", "fluid-drop-into-pool", "fluid-pour-over-obstacle", "fluid-droplet"}) {
    auto scene = read_fluid_scene_file(std::string(KINEMA_SOURCE_DIR "/scenes/") + name + ".json");
    ASSERT_TRUE(scene.has_value());
    const bool pour = std::string(name) == "fluid-pour-over-obstacle";
    auto run = FluidRun::create(*scene);
    ASSERT_TRUE(run.has_value());
    for (int f = 0; f < (pour ? 12 : 4); ++f) ASSERT_TRUE(run->frame().has_value()) << name << " frame " << f;
    glm::vec3 lo(1e9F), hi(-1e9F);
    for (const glm::vec3& p : scene->boundaries.at(0).mesh.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const auto& st = run->fluid().store();
    ASSERT_GT(st.size(), 0U) << name;
    std::uint32_t outside = 0, in_sphere = 0;
    for (std::size_t i = 0; i < st.size(); ++i) {
      const glm::vec3 p(st.column(Column::PositionX)[i], st.column(Column::PositionY)[i], st.column(Column::PositionZ)[i]);
      if (glm::any(glm::lessThan(p, lo)) || glm::any(glm::greaterThan(p, hi))) ++outside;
      // The icosphere of radius 0.06 at (0.2, 0.12, 0.1); its faces are at least 0.95 of the radius out.
      if (pour && glm::length(p - glm::vec3(0.2F, 0.12F, 0.1F)) < 0.95F * 0.06F) ++in_sphere;
    }
    EXPECT_EQ(outside, 0U) << name;
    EXPECT_EQ(in_sphere, 0U) << name;
    if (pour) {
      EXPECT_GT(st.size(), 200U);  // the pour has begun
    }
  }
}

// The shipped dam break at twice its particle radius (r = 5 mm, 1000 particles).
Result<FluidRun> coarse_dam_break() {
  auto scene = read_fluid_scene_file(KINEMA_SOURCE_DIR "/scenes/fluid-dam-break.json");
  if (!scene) return tl::unexpected(scene.error());
  scene->fluid.particle_radius = 0.005F;
  return FluidRun::create(*scene);
}

TEST(FluidScene, TheDamBreakFrontFollowsMartinAndMoyce) {
  // The shipped dam break at twice its particle radius (r = 5 mm, 1000 particles): the surge front
  // within 10% of Martin and Moyce 1952, Table 2, at all twelve of its times, read 0.2 in T* later
  // for the gate's opening (the shift the issue allows; the full-resolution run is in docs/sph.md).
  auto run = coarse_dam_break();
  ASSERT_TRUE(run.has_value()) << run.error().message;
  Fluid& fluid = run->fluid();
  ASSERT_EQ(fluid.size(), 1000U);
  const float a = 0.1F, r = 0.005F;
  const double table_t[] = {0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83};
  const double table_z[] = {1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44};
  for (int k = 0; k < 12; ++k) {
    const double t = (table_t[k] - 0.2) * std::sqrt(a / (2.0 * 9.81));
    ASSERT_TRUE(fluid.advance(t - fluid.stats().time).has_value());
    const double z = (surge_front(fluid, 0.0F, 0.0F, a, 4.0F * r) + r) / a;
    EXPECT_NEAR(z / table_z[k], 1.0, 0.1) << "T* = " << table_t[k] << ": Z* " << z << " against " << table_z[k];
  }
}

TEST(FluidScene, TheDamBreakRunsFrameByFramePastItsReflectionsWithoutAnUnphysicalSpeed) {
  // The same dam break frame by frame, as kinema run and the studio run it, for 1.5 s (the surge
  // climbs the far wall at 0.3 s and falls back). Landing each frame once took a step of 3 us, whose
  // density solve set particles moving at 150 m/s (t = 0.95 s) and blew up at 1.07 s. Energy bounds
  // every speed: a particle can at most fall from the column's top, sqrt(2 g 2a) = 2.0 m/s, plus the
  // surge's inviscid front speed 2 sqrt(g 2a) = 2.8 m/s; nothing may go faster than that sum.
  auto run = coarse_dam_break();
  ASSERT_TRUE(run.has_value()) << run.error().message;
  const double a = 0.1, bound = std::sqrt(2.0 * 9.81 * 2.0 * a) + 2.0 * std::sqrt(9.81 * 2.0 * a);
  for (int f = 0; f < 90; ++f) {
    auto ok = run->frame();
    ASSERT_TRUE(ok.has_value()) << "frame " << f << ": " << ok.error().message;
    ASSERT_LT(run->fluid().stats().max_speed, bound) << "frame " << f;
  }
}

TEST(FluidScene, AnInletPoursOneLatticeDiscPerSpacingTravelled) {
  // r = 5 mm (spacing 1 cm), a disc of radius 2.5 cm holds the 21 lattice points within it; at 0.6 m/s
  // for 0.5 s the layers travel 30 cm: 30 layers, 630 particles (no gravity, nothing in the way).
  const char* text = R"({"format": "kinema-fluid", "version": 1, "fps": 10, "frames": 5,
    "fluid": {"particleRadius": 0.005, "gravity": [0, 0, 0]},
    "inlets": [{"centre": [0, 0, 0], "radius": 0.025, "velocity": [0.6, 0, 0], "stop": 0.5}]})";
  auto scene = fluid_scene_from_json_text(text);
  ASSERT_TRUE(scene.has_value()) << scene.error().message;
  auto run = FluidRun::create(*scene);
  ASSERT_TRUE(run.has_value());
  for (int f = 0; f < 8; ++f) ASSERT_TRUE(run->frame().has_value());
  EXPECT_EQ(run->fluid().size(), 30U * 21U);
  // The same by steps (the studio's loop): the inlets are fed up to each step's end.
  auto stepped = FluidRun::create(*scene);
  ASSERT_TRUE(stepped.has_value());
  while (stepped->fluid().stats().time < 0.8) ASSERT_TRUE(stepped->step().has_value());
  EXPECT_EQ(stepped->fluid().size(), 30U * 21U);
  // Each particle moves on at the inlet's speed in a fluid with no pressure (a single file of discs).
  float slowest = 1e9F;
  for (const float vx : run->fluid().store().column(Column::VelocityX)) slowest = std::min(slowest, vx);
  EXPECT_GT(slowest, 0.5F);
}

TEST(FluidScene, NamesTheBadFieldByItsPath) {
  const auto message = [](const std::string& text) {
    auto s = fluid_scene_from_json_text(text);
    return s ? std::string("(read)") : s.error().message;
  };
  const std::string head = R"({"format": "kinema-fluid", "version": 1, )";
  const std::string block = R"("blocks": [{"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]}])";
  EXPECT_EQ(message(R"({"format": "kinema-particles", "version": 1})"), "format: expected \"kinema-fluid\", found \"kinema-particles\"");
  EXPECT_EQ(message(head + R"("fluid": {"solver": "sph"}, )" + block + "}"), "fluid.solver: expected \"dfsph\", \"becker2007\" or \"mueller2003\", found \"sph\"");
  EXPECT_EQ(message(head + R"("fluid": {"gravity": [0, -9.81]}, )" + block + "}"), "fluid.gravity: expected [x, y, z], found [0,-9.81]");
  EXPECT_EQ(message(head + R"("fluid": {"threads": 0}, )" + block + "}"), "fluid.threads: expected an integer from 1 to 256, found 0");
  EXPECT_EQ(message(head + R"("blocks": [{"min": [0, 0, 0], "max": [0.1, 0, 0.1]}]})"), "blocks[0]: expected max above min on every axis");
  EXPECT_EQ(message(head + R"("boundaries": [{"box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "mesh": {}}], )" + block + "}"),
            "boundaries[0]: expected one of \"box\" ({\"min\", \"max\"}) or \"mesh\"");
  EXPECT_EQ(message(head + R"("inlets": [{"centre": [0, 0, 0], "velocity": [0, 0, 0]}]})"),
            "inlets[0].velocity: expected a speed from 0.01 to 100 m/s, found 0");
  EXPECT_EQ(message(head + R"("fps": 0, )" + block + "}"), "fps: expected a number from 1.000000 to 10000.000000, found 0");
  EXPECT_EQ(message(head + R"("name": "empty"})"), "blocks: a scene needs fluid (a block or an inlet)");
  EXPECT_EQ(message("{\"format\": "), "not valid JSON");
  // A range error from the fluid itself names the field too.
  auto scene = fluid_scene_from_json_text(head + R"("fluid": {"cfl": 3}, )" + block + "}");
  ASSERT_TRUE(scene.has_value());
  auto run = FluidRun::create(*scene);
  ASSERT_FALSE(run.has_value());
  EXPECT_EQ(run.error().message, "fluid: cfl: expected 0.01 .. 1, found 3");
  // Surface tension and adhesion are read (and refused out of range, by name).
  scene = fluid_scene_from_json_text(head + R"("fluid": {"surfaceTension": -1}, "boundaries": [{"box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "container": true, "adhesion": 2}], )" + block + "}");
  ASSERT_TRUE(scene.has_value());
  EXPECT_EQ(scene->fluid.surface_tension, -1.0F);
  EXPECT_EQ(scene->boundaries.at(0).desc.adhesion, 2.0F);
  run = FluidRun::create(*scene);
  ASSERT_FALSE(run.has_value());
  EXPECT_EQ(run.error().message, "fluid: surfaceTension: expected 0 .. 100, found -1");
}

float float_at(const std::string& bytes, std::size_t offset, bool big) {
  char b[4];
  std::memcpy(b, bytes.data() + offset, 4);
  if (big) {
    std::swap(b[0], b[3]);
    std::swap(b[1], b[2]);
  }
  float v;
  std::memcpy(&v, b, 4);
  return v;
}

TEST(FluidFrame, LaysOutPlyAndVtkAsTheirSpecificationsSay) {
  FluidDesc d;
  d.gravity = glm::vec3(0.0F);
  auto f = Fluid::create(d);
  ASSERT_TRUE(f.has_value());
  ASSERT_TRUE(f->add_particle({1.0F, 2.0F, 3.0F}, {4.0F, 5.0F, 6.0F}).has_value());
  ASSERT_TRUE(f->add_particle({-1.0F, -2.0F, -3.0F}, {0.0F, 0.0F, 0.0F}).has_value());
  const std::string ply = fluid_frame_bytes(*f, FluidFrameFormat::Ply);
  const std::size_t body = ply.find("end_header\n") + 11;
  ASSERT_EQ(ply.size(), body + 2 * 8 * 4);
  EXPECT_NE(ply.find("element vertex 2\n"), std::string::npos);
  const float expected[8] = {1, 2, 3, 4, 5, 6, 1000, 0};  // x y z, v, the rest density, no pressure yet
  for (int k = 0; k < 8; ++k) EXPECT_EQ(float_at(ply, body + 4 * k, false), expected[k]) << k;
  const std::string vtk = fluid_frame_bytes(*f, FluidFrameFormat::Vtk);
  const std::size_t points = vtk.find("POINTS 2 float\n") + 15;
  EXPECT_EQ(float_at(vtk, points, true), 1.0F);
  EXPECT_EQ(float_at(vtk, points + 20, true), -3.0F);
  const std::size_t velocity = vtk.find("VECTORS velocity float\n") + 23;
  EXPECT_EQ(float_at(vtk, velocity + 8, true), 6.0F);
  EXPECT_NE(vtk.find("VERTICES 2 4\n"), std::string::npos);
  EXPECT_NE(vtk.find("SCALARS pressure float 1\nLOOKUP_TABLE default\n"), std::string::npos);
}

}  // namespace
}  // namespace kinema::sph
