// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/scene_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "kinema/particles/frame_io.h"

namespace kinema::particles {
namespace {

TEST(SceneJson, ReadsEveryShippedScene) {
  for (const char* name : {"cloth", "fire", "fireworks", "fountain", "lecture-euler", "rope", "smoke", "snow"}) {
    auto scene = read_scene_file(std::string(KINEMA_SOURCE_DIR "/scenes/") + name + ".json");
    ASSERT_TRUE(scene) << scene.error().message;
    EXPECT_TRUE(ParticleSystem::create(scene->system)) << name;
  }
}

TEST(SceneJson, TheLecturesSceneGivesTheLecturesSteps) {
  auto scene = read_scene_file(KINEMA_SOURCE_DIR "/scenes/lecture-euler.json");
  ASSERT_TRUE(scene) << scene.error().message;
  auto system = ParticleSystem::create(scene->system).value();
  const float expected[3][2] = {{0.1F, 0.2F}, {0.2F, -0.6F}, {0.3F, -2.4F}};
  for (const auto& e : expected) {
    ASSERT_TRUE(system.step(scene->dt));
    EXPECT_NEAR(system.store().column(Column::PositionX)[0], e[0], 1e-6);
    EXPECT_NEAR(system.store().column(Column::PositionY)[0], e[1], 2e-6);
  }
}

// The cloth falls onto a ball: collisions at every substep keep it whole (tested once per frame,
// neighbours sank into the ball between tests, came out on opposite sides and tore the cloth apart).
TEST(SceneJson, TheClothSceneDrapesOverTheBallWithoutTearing) {
  auto scene = read_scene_file(KINEMA_SOURCE_DIR "/scenes/cloth.json");
  ASSERT_TRUE(scene) << scene.error().message;
  auto system = ParticleSystem::create(scene->system).value();
  for (int f = 0; f < 150; ++f) ASSERT_TRUE(system.step(scene->dt));
  const auto& st = system.store();
  const Collider& ball = scene->system.colliders[0];
  int resting = 0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    const float dx = st.column(Column::PositionX)[i] - ball.center.x, dy = st.column(Column::PositionY)[i] - ball.center.y;
    const float dz = st.column(Column::PositionZ)[i] - ball.center.z;
    const float d = std::sqrt(dx * dx + dy * dy + dz * dz);
    EXPECT_GE(d, ball.radius) << i;
    resting += d < ball.radius + 0.01F;
  }
  EXPECT_GT(resting, 10);
  for (const Spring& sp : system.springs().springs) {
    const float dx = st.column(Column::PositionX)[sp.b] - st.column(Column::PositionX)[sp.a];
    const float dy = st.column(Column::PositionY)[sp.b] - st.column(Column::PositionY)[sp.a];
    const float dz = st.column(Column::PositionZ)[sp.b] - st.column(Column::PositionZ)[sp.a];
    ASSERT_LT(std::sqrt(dx * dx + dy * dy + dz * dz), 1.25F * sp.rest);
  }
}

TEST(SceneJson, NamesTheJsonPathOfABadField) {
  const auto error = [](const char* text) {
    auto s = scene_from_json_text(text);
    return s ? std::string("(read)") : s.error().message;
  };
  EXPECT_EQ(error(R"({"emitters": [{"rate": "lots"}]})"), "emitters[0].rate: expected a number, found \"lots\"");
  EXPECT_EQ(error(R"({"emitters": [{"speed": [1]}]})"), "emitters[0].speed: expected a number, [mean, variance] or {\"mean\", \"variance\"}, found [1]");
  EXPECT_EQ(error(R"({"emitters": [{"shape": "torus"}]})").rfind("emitters[0].shape: expected point, line", 0), 0u);
  EXPECT_EQ(error(R"({"forces": {"gravity": [0, -9.81]}})"), "forces.gravity: expected [x, y, z], found [0,-9.81]");
  EXPECT_EQ(error(R"({"colliders": [{"restitution": 2}]})"), "colliders[0].restitution: expected 0 to 1, found 2");
  EXPECT_EQ(error(R"({"capacity": 1e12})"), "capacity: expected an integer from 1 to 67108864, found 1000000000000.0");
  EXPECT_EQ(error(R"({"integrator": "leapfrog"})").rfind("integrator: expected explicitEuler", 0), 0u);
  EXPECT_EQ(error(R"({"emiters": []})"), "emiters: not a field here (a misspelling?)");
  EXPECT_EQ(error("{").rfind("not valid JSON", 0), 0u);
  EXPECT_EQ(error(R"({"forces": {"vortices": [{"axis": [0, 0, 0]}]}})"), "forces.vortices[0]: expected a finite centre and a non-zero axis");
  EXPECT_EQ(error(R"({"forces": {"turbulence": {"amplitude": 1, "scale": 0}}})"), "forces.turbulence.scale: expected > 0, found 0");
  EXPECT_EQ(error(R"({"colliders": [{"shape": "mesh", "mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 3]]}}]})"),
            "colliders[0].mesh.triangles[0][2]: expected a vertex index below 3, found 3");
  EXPECT_EQ(error(R"({"colliders": [{"shape": "mesh"}]})"), "colliders[0].mesh: missing (a mesh collider needs one)");
  EXPECT_EQ(error(R"({"colliders": [{"shape": "cylinder"}]})"), "colliders[0].shape: expected plane, sphere, box or mesh, found \"cylinder\"");
  EXPECT_EQ(error(R"({"emitters": [{"subEmitters": [{"emitters": [4]}]}]})"), "emitters[0].subEmitters[0].emitters: no emitter 4 (there are 1)");
  EXPECT_EQ(error(R"({"ropes": [{"segments": 0}]})"), "ropes[0].segments: expected an integer from 1 to 100000, found 0");
  EXPECT_EQ(error(R"({"capacity": 10, "cloths": [{"columns": 4, "rows": 4}]})"), "capacity: the ropes and cloths need 16 particles, found 10");
  EXPECT_EQ(error(R"({"cloths": [{"pin": "top"}]})"), "cloths[0].pin: expected none, corners or edge, found \"top\"");
  EXPECT_EQ(error(R"({"render": {"blending": "screen"}})"), "render.blending: expected one of normal, additive, found \"screen\"");
  EXPECT_EQ(error(R"({"emitters": [{"shape": "mesh"}]})"), "emitters[0].mesh: a mesh emitter needs a mesh");
}

TEST(SceneJson, ReadsMeshesFromObjFilesBesideTheScene) {
  const std::string dir = ::testing::TempDir() + "/kinema_scene_mesh";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/wall.obj") << "v 1 -5 -5\nv 1 5 -5\nv 1 5 5\nv 1 -5 5\nf 1 2 3 4\n";
  std::ofstream(dir + "/scene.json") << R"({"forces": {"gravity": [0, 0, 0]},
    "emitters": [{"direction": [1, 0, 0], "speed": 300, "bursts": [{"time": 0, "count": 10}], "spread": 0.2}],
    "colliders": [{"shape": "mesh", "mesh": {"obj": "wall.obj", "scale": 2, "position": [-1, 0, 0]}}]})";
  auto scene = read_scene_file(dir + "/scene.json");
  ASSERT_TRUE(scene) << scene.error().message;
  auto system = ParticleSystem::create(scene->system).value();
  ASSERT_TRUE(system.step(0.1F));  // 30 m in a step, through a wall at x = 2 x 1 - 1 = 1
  for (float x : system.store().column(Column::PositionX)) EXPECT_LT(x, 1.0F);
  std::ofstream(dir + "/bad.json") << R"({"colliders": [{"shape": "mesh", "mesh": {"obj": "missing.obj"}}]})";
  EXPECT_EQ(read_scene_file(dir + "/bad.json").error().message,
            dir + "/bad.json: colliders[0].mesh.obj: " + dir + "/missing.obj: cannot open the file");
}

// Colour, alpha and size over life are anim tracks over the normalised age: a particle half-way
// through its life has the curves' values at 0.5.
TEST(OverLife, DrivesColourAlphaAndSizeByTheNormalisedAge) {
  auto scene = scene_from_json_text(R"({
    "dt": 0.1, "forces": {"gravity": [0, 0, 0]},
    "emitters": [{"bursts": [{"time": 0, "count": 1}], "lifetime": 2, "size": 0.5}],
    "overLife": {"color": [[0, 1, 0, 0], [1, 0, 0, 1]], "alpha": [[0, 1], [1, 0]], "size": [[0, 1], [1, 3]]}})");
  ASSERT_TRUE(scene) << scene.error().message;
  auto system = ParticleSystem::create(scene->system).value();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(system.step(0.1F));  // age 1 s of 2: u = 0.5
  const auto& st = system.store();
  EXPECT_NEAR(st.column(Column::ColorR)[0], 0.5, 1e-5);
  EXPECT_NEAR(st.column(Column::ColorB)[0], 0.5, 1e-5);
  EXPECT_NEAR(st.column(Column::ColorA)[0], 0.5, 1e-5);
  EXPECT_NEAR(st.column(Column::Size)[0], 0.5 * 2.0, 1e-5);  // born 0.5, times 2 at u = 0.5
  EXPECT_EQ(scene_from_json_text(R"({"overLife": {"alpha": [[0.5, 1], [0.2, 0]]}})").error().message.rfind("overLife.alpha: keys[1].time", 0), 0u);
  EXPECT_EQ(scene_from_json_text(R"({"overLife": {"color": [[0, "#zzz"]]}})").error().message.rfind("overLife.color[0][1]: expected a CSS hex colour", 0), 0u);
}

TEST(FrameIo, WritesABinaryPlyThatReadsBack) {
  ParticleStore s = ParticleStore::create(4).value();
  s.spawn(2);
  s.column(Column::PositionX)[1] = 1.5F;
  s.column(Column::VelocityZ)[1] = -2.0F;
  s.column(Column::ColorR)[1] = 0.5F;  // linear 0.5 is sRGB 188
  s.column(Column::Size)[1] = 0.25F;
  const std::string bytes = frame_bytes(s, FrameFormat::Ply);
  const std::size_t body = bytes.find("end_header\n");
  ASSERT_NE(body, std::string::npos);
  EXPECT_NE(bytes.find("element vertex 2\n"), std::string::npos);
  const char* p = bytes.data() + body + 11;
  ASSERT_EQ(bytes.size() - (body + 11), 2u * 32u);  // 7 floats and 4 bytes per particle
  float x, vz, size;
  std::memcpy(&x, p + 32, 4);
  std::memcpy(&vz, p + 32 + 20, 4);
  std::memcpy(&size, p + 32 + 28, 4);
  EXPECT_EQ(x, 1.5F);
  EXPECT_EQ(vz, -2.0F);
  EXPECT_EQ(static_cast<unsigned char>(p[32 + 24]), 188);
  EXPECT_EQ(size, 0.25F);
  const std::string csv = frame_bytes(s, FrameFormat::Csv);
  EXPECT_EQ(csv.rfind("x,y,z,vx,vy,vz,r,g,b,a,size,age\n", 0), 0u);
  EXPECT_NE(csv.find("\n1.5,0,0,0,0,-2,0.5,"), std::string::npos);
}

}  // namespace
}  // namespace kinema::particles
