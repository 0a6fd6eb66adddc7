// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// glTF import checked against three.js: ../shared/data/gltf/*/reference_samples.json hold three.js
// 0.187's GLTFLoader samples of every animated node's local TRS and weights (see that folder's
// README). Kinema must agree within 1e-5, q and -q being the same rotation.
#include "kinema/anim/gltf.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace kinema::anim {
namespace {

const std::string kData = KINEMA_SHARED_DATA_DIR "/gltf/";

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

void expect_matches_reference(const std::string& model, const std::string& file) {
  const std::string ref_path = kData + model + "/reference_samples.json";
  ASSERT_TRUE(std::filesystem::exists(ref_path)) << ref_path << " is missing: these tests need ../shared/data beside the checkout";
  const nlohmann::json ref = read_json(ref_path);
  ASSERT_FALSE(ref.is_discarded());
  auto gltf = read_gltf(kData + model + "/" + file);
  ASSERT_TRUE(gltf) << gltf.error().message;
  const std::vector<double> times = ref["times"].get<std::vector<double>>();
  auto sampled = sample_nodes(*gltf, times);
  ASSERT_TRUE(sampled) << sampled.error().message;
  ASSERT_EQ(sampled->size(), ref["nodes"].size()) << model;
  double worst = 0.0;
  for (std::size_t n = 0; n < sampled->size(); ++n) {
    const NodeSamples& mine = (*sampled)[n];
    const nlohmann::json& theirs = ref["nodes"][n];
    ASSERT_EQ(mine.node, theirs["node"].get<int>());
    if (theirs.contains("name")) {
      EXPECT_EQ(mine.name, theirs["name"].get<std::string>());
    }
    ASSERT_EQ(mine.poses.size(), theirs["samples"].size());
    for (std::size_t i = 0; i < times.size(); ++i) {
      const NodePose& p = mine.poses[i];
      const nlohmann::json& s = theirs["samples"][i];
      const auto t = s["translation"].get<std::vector<double>>();
      const auto r = s["rotation"].get<std::vector<double>>();
      const auto sc = s["scale"].get<std::vector<double>>();
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(p.translation[c] - t[c]));
        worst = std::max(worst, std::abs(p.scale[c] - sc[c]));
        EXPECT_NEAR(p.translation[c], t[c], 1e-5) << model << " node " << mine.node << " t=" << times[i];
        EXPECT_NEAR(p.scale[c], sc[c], 1e-5) << model << " node " << mine.node << " t=" << times[i];
      }
      const double sign = p.rotation.x * r[0] + p.rotation.y * r[1] + p.rotation.z * r[2] + p.rotation.w * r[3] < 0 ? -1 : 1;
      const double q[4] = {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w};
      for (int c = 0; c < 4; ++c) {
        worst = std::max(worst, std::abs(sign * q[c] - r[c]));
        EXPECT_NEAR(sign * q[c], r[c], 1e-5) << model << " node " << mine.node << " t=" << times[i];
      }
      if (s.contains("weights")) {
        const auto w = s["weights"].get<std::vector<double>>();
        ASSERT_EQ(p.weights.size(), w.size());
        for (std::size_t c = 0; c < w.size(); ++c) EXPECT_NEAR(p.weights[c], w[c], 1e-5);
      }
    }
  }
  std::cout << model << ": worst difference from three.js " << worst << "\n";
}

TEST(GltfImport, MatchesThreeJsOnInterpolationTest) { expect_matches_reference("InterpolationTest", "InterpolationTest.gltf"); }
TEST(GltfImport, MatchesThreeJsOnAnimatedCube) { expect_matches_reference("AnimatedCube", "AnimatedCube.gltf"); }
TEST(GltfImport, MatchesThreeJsOnBoxAnimated) { expect_matches_reference("BoxAnimated", "BoxAnimated.gltf"); }
TEST(GltfImport, MatchesThreeJsOnAnimatedMorphCube) { expect_matches_reference("AnimatedMorphCube", "AnimatedMorphCube.gltf"); }

TEST(GltfImport, ReadsSkinnedModelsClipsAndHierarchy) {
  auto man = read_gltf(kData + "CesiumMan/CesiumMan.gltf");
  ASSERT_TRUE(man) << man.error().message;
  ASSERT_EQ(man->clips.size(), 1u);
  EXPECT_EQ(man->clips[0].channels.size(), 57u);
  int with_parent = 0;
  for (const GltfNode& n : man->nodes) with_parent += n.parent >= 0;
  EXPECT_GT(with_parent, 19);
  auto clip = Clip::build(man->clips[0]);
  ASSERT_TRUE(clip) << clip.error().message;
  EXPECT_NEAR(clip->duration(), 2.0, 0.05);
}

// A copy of a sample file with one thing broken, in a temporary folder (the .bin copied beside it).
std::string broken_copy(const std::string& model, const std::string& file, const std::string& bin,
                        const std::function<void(nlohmann::json&)>& edit) {
  // A folder of the test's own: ctest runs the tests of this file in parallel processes.
  const std::string dir = ::testing::TempDir() + "kinema_gltf_" + model + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kData + model + "/" + bin, dir + "/" + bin, std::filesystem::copy_options::overwrite_existing);
  nlohmann::json j = read_json(kData + model + "/" + file);
  edit(j);
  std::ofstream(dir + "/" + file) << j.dump();
  return dir + "/" + file;
}

TEST(GltfImport, NamesTheAccessorSamplerOrChannelAtFault) {
  const auto error = [](const std::function<void(nlohmann::json&)>& edit) {
    const std::string path = broken_copy("AnimatedCube", "AnimatedCube.gltf", "AnimatedCube.bin", edit);
    auto r = read_gltf(path);
    return r ? std::string("(read)") : r.error().message.substr(path.size() + 2);
  };
  EXPECT_EQ(error([](nlohmann::json& j) { j["animations"][0]["channels"][0]["sampler"] = 9; }),
            "animations[0].channels[0]: sampler 9 does not exist");
  EXPECT_EQ(error([](nlohmann::json& j) { j["animations"][0]["samplers"][0]["interpolation"] = "SMOOTH"; })
                .rfind("animations[0].samplers[0].interpolation", 0),
            0u);
  const std::string wrong_type = error([](nlohmann::json& j) {
    const int out = j["animations"][0]["samplers"][0]["output"];
    j["accessors"][out]["type"] = "VEC3";
  });
  EXPECT_NE(wrong_type.find("output: accessor"), std::string::npos) << wrong_type;
  EXPECT_NE(wrong_type.find("expected type VEC4, found VEC3"), std::string::npos) << wrong_type;
  const std::string too_long = error([](nlohmann::json& j) {
    const int in = j["animations"][0]["samplers"][0]["input"];
    j["accessors"][in]["count"] = 1000;
  });
  EXPECT_NE(too_long.find("input: accessor"), std::string::npos) << too_long;
  EXPECT_NE(too_long.find("bytes of bufferView"), std::string::npos) << too_long;
  auto missing = read_gltf("/nonexistent/x.gltf");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message.rfind("/nonexistent/x.gltf: ", 0), 0u);
}

// Morph targets: AnimatedMorphCube's two targets (POSITION and NORMAL displacements) on its one
// primitive, and a target made sparse reads as the dense one where its index says.
TEST(GltfImport, ReadsMorphTargetsDenseAndSparse) {
  auto cube = read_gltf(kData + "AnimatedMorphCube/AnimatedMorphCube.gltf");
  ASSERT_TRUE(cube) << cube.error().message;
  ASSERT_EQ(cube->morph_primitives.size(), 1U);
  const GltfMorphPrimitive& p = cube->morph_primitives[0];
  EXPECT_EQ(p.name, "Cube");
  EXPECT_EQ(p.positions.size(), 3U * 24U);
  ASSERT_EQ(p.position_targets.size(), 2U);
  ASSERT_EQ(p.normal_targets.size(), 2U);
  EXPECT_EQ(p.indices.size(), 36U);
  EXPECT_EQ(p.weights, (std::vector<double>{0.0, 0.0}));
  // Target 0's POSITION as a sparse accessor over zeros: one index (the first of the mesh's index
  // buffer, unsigned shorts) and one value (the first element of the dense displacements).
  const std::string path = broken_copy("AnimatedMorphCube", "AnimatedMorphCube.gltf", "AnimatedMorphCube.bin", [](nlohmann::json& j) {
    nlohmann::json& a = j["accessors"][4];
    a.erase("bufferView");
    a["sparse"] = {{"count", 1}, {"indices", {{"bufferView", 9}, {"componentType", 5123}}}, {"values", {{"bufferView", 4}}}};
  });
  auto sparse = read_gltf(path);
  ASSERT_TRUE(sparse) << sparse.error().message;
  const std::vector<float>& t = sparse->morph_primitives[0].position_targets[0];
  const std::uint32_t first = p.indices[0];
  for (std::size_t v = 0; v < 24; ++v) {
    for (int c = 0; c < 3; ++c) {
      const float want = v == first ? p.position_targets[0][static_cast<std::size_t>(c)] : 0.0F;
      EXPECT_EQ(t[3 * v + static_cast<std::size_t>(c)], want) << "vertex " << v;
    }
  }
}

TEST(GltfImport, NamesTheMorphTargetAtFault) {
  const auto error = [](const std::function<void(nlohmann::json&)>& edit) {
    const std::string path = broken_copy("AnimatedMorphCube", "AnimatedMorphCube.gltf", "AnimatedMorphCube.bin", edit);
    auto r = read_gltf(path);
    return r ? std::string("(read)") : r.error().message.substr(path.size() + 2);
  };
  EXPECT_EQ(error([](nlohmann::json& j) { j["meshes"][0]["extras"]["targetNames"] = {"thin"}; }),
            "meshes[0].extras.targetNames: 1 names for 2 targets");
  EXPECT_EQ(error([](nlohmann::json& j) { j["meshes"][0]["primitives"][0]["targets"][1]["POSITION"] = 10; }).rfind(
                "meshes[0].primitives[0].targets[1].POSITION: accessor 10: expected type VEC3", 0),
            0U);
  const std::string wrong_count = error([](nlohmann::json& j) { j["accessors"][7]["count"] = 12; });
  EXPECT_EQ(wrong_count, "meshes[0].primitives[0].targets[1].POSITION: accessor 7 has 12 elements for 24 vertices");
  // Sparse indices must increase: the mesh's own index buffer (0, 1, 2, 0, ...) does not for long.
  const std::string unsorted = error([](nlohmann::json& j) {
    j["accessors"][4]["sparse"] = {{"count", 12}, {"indices", {{"bufferView", 9}, {"componentType", 5123}}}, {"values", {{"bufferView", 4}}}};
  });
  EXPECT_NE(unsorted.find("accessor 4: sparse.indices: index "), std::string::npos) << unsorted;
  EXPECT_NE(unsorted.find("not above the one before"), std::string::npos) << unsorted;
}

TEST(GltfExport, WritesClipsThatReadBackToTheSameSamples) {
  RawClip clip;
  clip.name = "export";
  const auto key = [](double t, std::vector<double> v, Interpolation i) {
    RawKey k;
    k.time = t;
    k.value = std::move(v);
    k.interpolation = i;
    return k;
  };
  RawTrack pos{ValueType::Vec3, 0, {key(0, {0, 0, 0}, Interpolation::CatmullRom), key(1, {1, 2, 0}, Interpolation::CatmullRom),
                                    key(2, {3, 0, 1}, Interpolation::CatmullRom), key(3, {0, 1, 0}, Interpolation::Linear)}};
  RawTrack rot{ValueType::Rotation, 0, {key(0, {0, 0, 0, 1}, Interpolation::Linear), key(2, {0, 0.7071067811865476, 0, 0.7071067811865476}, Interpolation::Linear)}};
  RawTrack eased{ValueType::Scale, 0, {key(0, {1, 1, 1}, Interpolation::Linear), key(1, {2, 2, 2}, Interpolation::Linear)}};
  eased.keys[0].easing = Ease::QuadInOut;
  RawTrack weights{ValueType::Weights, 2, {key(0, {0, 1}, Interpolation::Step), key(1, {1, 0}, Interpolation::Step)}};
  RawTrack colour{ValueType::Color3, 0, {key(0, {1, 0, 0}, Interpolation::Linear)}};
  clip.channels = {{{"ball", -1, "translation"}, pos}, {{"ball", -1, "rotation"}, rot}, {{"ball", -1, "scale"}, eased},
                   {{"face", -1, "weights"}, weights}, {{"ball", -1, "color"}, colour}};
  const std::string path = ::testing::TempDir() + "kinema_export.gltf";
  auto warnings = write_gltf(path, std::span<const RawClip>(&clip, 1));
  ASSERT_TRUE(warnings) << warnings.error().message;
  ASSERT_EQ(warnings->size(), 1u);  // the colour
  EXPECT_NE((*warnings)[0].find("ball/color"), std::string::npos);
  auto back = read_gltf(path);
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->clips.size(), 1u);
  EXPECT_EQ(back->clips[0].channels[0].track.keys[0].interpolation, Interpolation::CubicSpline);
  EXPECT_EQ(back->clips[0].channels[1].track.keys[0].interpolation, Interpolation::Linear);
  EXPECT_EQ(back->clips[0].channels[3].track.keys[0].interpolation, Interpolation::Step);
  const Clip original = Clip::build(clip).value();
  const Clip read = Clip::build(back->clips[0]).value();
  std::vector<float> a(original.value_count()), b(read.value_count());
  for (double t = 0.0; t <= 3.0; t += 1.0 / 30) {
    original.sample(t, a);
    read.sample(t, b);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-5) << "translation at " << t;      // exact (CUBICSPLINE)
    for (int c = 3; c < 7; ++c) EXPECT_NEAR(a[c], b[c], 1e-6) << "rotation at " << t;         // exact (LINEAR slerp)
    for (int c = 7; c < 10; ++c) EXPECT_NEAR(a[c], b[c], 2e-4) << "baked scale at " << t;     // baked at 60 fps
    for (int c = 10; c < 12; ++c) EXPECT_EQ(a[c], b[c]) << "weights at " << t;                // exact (STEP)
  }
  // Atomic: nothing left beside the file.
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp-kinema"));
}

}  // namespace
}  // namespace kinema::anim
