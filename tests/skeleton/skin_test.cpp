// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/skin.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/pose.h"
#include "tools/three_names.h"

namespace kinema::skeleton {
namespace {

const std::string kData = KINEMA_SHARED_DATA_DIR "/gltf/";

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

// Kinema against three.js r187 (reference_skinning.json: Bone.matrixWorld positions and
// SkinnedMesh.getVertexPosition, linear blend skinning) at the reference's nine times. The issue asks
// for agreement within 1e-5 of the model's size.
struct Agreement {
  double joints = 0.0;    // worst joint distance / model size
  double vertices = 0.0;  // worst vertex distance / model size
  std::vector<double> vertices_by_frame;
  std::size_t checked = 0;
};

using test::three_name;

// The reference plays its clip through an AnimationAction, whose default is LoopRepeat: a time at or
// past the duration wraps to the start (CesiumMan's t = 2 is its first key again).
double three_loop_time(double t, double duration) { return duration > 0.0 ? t - duration * std::floor(t / duration) : t; }

Agreement compare_with_three(const std::string& model, SkinningMethod method = SkinningMethod::LinearBlend) {
  const nlohmann::json ref = read_json(kData + model + "/reference_skinning.json");
  EXPECT_FALSE(ref.is_discarded()) << model;
  auto character = read_gltf_character(kData + model + "/" + ref["model"].get<std::string>());
  EXPECT_TRUE(character) << character.error().message;
  Agreement a;
  if (!character) return a;
  const Character& c = *character;
  EXPECT_FALSE(c.clips.empty());
  EXPECT_EQ(c.meshes.size(), ref["meshes"].size());
  // The model's size: the diagonal of the box around every reference vertex and joint.
  glm::dvec3 lo(1e30), hi(-1e30);
  for (const auto& m : ref["meshes"])
    for (const auto& frame : m["positions"])
      for (std::size_t i = 0; i + 2 < frame.size(); i += 3) {
        const glm::dvec3 p(frame[i].get<double>(), frame[i + 1].get<double>(), frame[i + 2].get<double>());
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
  const double size = glm::length(hi - lo);
  EXPECT_GT(size, 0.0);
  ClipSampler sampler(c.skeleton, c.clips[0]);
  Pose pose;
  std::vector<glm::mat4> world(c.skeleton.joint_count());
  const auto& times = ref["times"];
  for (std::size_t f = 0; f < times.size(); ++f) {
    sampler.sample(three_loop_time(times[f].get<double>(), c.clips[0].duration()), pose);
    double frame_worst = 0.0;
    local_to_model(c.skeleton, pose, world);
    const CharacterSkin& skin = c.skins[0];
    EXPECT_EQ(skin.joints.size(), ref["joints"].size());
    for (std::size_t j = 0; j < std::min(skin.joints.size(), ref["joints"].size()); ++j) {
      const auto& p = ref["joints"][j]["positions"][f];
      const glm::dvec3 theirs(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      const glm::dvec3 ours(world[static_cast<std::size_t>(skin.joints[j])][3]);
      a.joints = std::max(a.joints, glm::length(ours - theirs) / size);
      EXPECT_EQ(three_name(c.skeleton.names()[static_cast<std::size_t>(skin.joints[j])]), ref["joints"][j]["name"].get<std::string>());
    }
    for (std::size_t m = 0; m < std::min(c.meshes.size(), ref["meshes"].size()); ++m) {
      const auto& rm = ref["meshes"][m];
      const Skin& s = c.meshes[m].skin;
      EXPECT_EQ(s.vertex_count(), rm["vertexCount"].get<std::size_t>());
      std::vector<glm::mat4> matrices(s.joint_count());
      skinning_matrices(s, world, matrices);
      std::vector<float> positions(3 * s.vertex_count());
      skin_vertices(s, method, matrices, positions);
      const auto& frame = rm["positions"][f];
      for (std::size_t k = 0; k < rm["vertices"].size(); ++k) {
        const std::size_t v = rm["vertices"][k].get<std::size_t>();
        const glm::dvec3 theirs(frame[3 * k].get<double>(), frame[3 * k + 1].get<double>(), frame[3 * k + 2].get<double>());
        const glm::dvec3 ours(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
        frame_worst = std::max(frame_worst, glm::length(ours - theirs) / size);
        ++a.checked;
      }
    }
    a.vertices = std::max(a.vertices, frame_worst);
    a.vertices_by_frame.push_back(frame_worst);
  }
  return a;
}

TEST(SkinningAgainstThreeJs, SimpleSkinAgreesWithin1e5OfItsSizeWhereItsKeysAreUnitQuaternions) {
  const Agreement a = compare_with_three("SimpleSkin");
  EXPECT_EQ(a.checked, 90u);
  EXPECT_LT(a.joints, 1e-5);
  // The file's keys are rounded to three digits: (0, 0, 0.707, 0.707) has length 0.99985 and
  // (0, 0, 0.383, 0.924) 1.00023. Kinema's rotation tracks normalise what they sample (glTF requires
  // unit quaternions); three.js's slerp does not, and its Matrix4.compose turns |q|^2 into a scale
  // of up to 4.6e-4 at 1 m from the joint: 1.6e-4 of the model's size. So the frames sampled between
  // unit keys (t = 0, 2.75, 5.5) agree within the 1e-5, the others within that scale.
  ASSERT_EQ(a.vertices_by_frame.size(), 9u);
  for (std::size_t f : {0u, 4u, 8u}) EXPECT_LT(a.vertices_by_frame[f], 1e-5) << "frame " << f;
  EXPECT_LT(a.vertices, 2e-4);
  EXPECT_GT(a.vertices, 1e-5);  // the non-unit keys do show: three.js did not normalise them
}

TEST(SkinningAgainstThreeJs, RiggedSimpleAgreesWithin1e5OfItsSize) {
  const Agreement a = compare_with_three("RiggedSimple");
  EXPECT_EQ(a.checked, 9u * 160u);
  EXPECT_LT(a.joints, 1e-5);
  EXPECT_LT(a.vertices, 1e-5);
}

TEST(SkinningAgainstThreeJs, CesiumManAgreesWithin1e5OfItsSize) {
  const Agreement a = compare_with_three("CesiumMan");
  EXPECT_EQ(a.checked, 9u * 156u);
  EXPECT_LT(a.joints, 1e-5);
  EXPECT_LT(a.vertices, 1e-5);
}

// A two-joint bar along x: vertices from x = 0 to 2, weights blending from joint 0 to joint 1 around x = 1.
RawSkin bar(int vertices) {
  RawSkin raw;
  raw.joints = {0, 1};
  raw.inverse_bind = {glm::mat4(1.0F), glm::translate(glm::mat4(1.0F), glm::vec3(-1, 0, 0))};
  raw.influences = 2;
  for (int i = 0; i < vertices; ++i) {
    const float x = 2.0F * static_cast<float>(i) / static_cast<float>(vertices - 1);
    for (float y : {-0.1F, 0.1F}) {
      raw.positions.emplace_back(x, y, 0.0F);
      raw.normals.emplace_back(0.0F, y > 0 ? 1.0F : -1.0F, 0.0F);
      const float w1 = std::clamp(x - 0.5F, 0.0F, 1.0F);
      raw.vertex_joints.insert(raw.vertex_joints.end(), {0u, 1u});
      raw.vertex_weights.insert(raw.vertex_weights.end(), {1.0F - w1, w1});
    }
  }
  return raw;
}

std::string skin_error(const std::function<void(RawSkin&)>& edit) {
  RawSkin raw = bar(5);
  edit(raw);
  auto s = Skin::build(raw, 2);
  return s ? std::string("(built)") : s.error().message;
}

TEST(Skin, NamesTheVertexAndInfluenceOfBadWeights) {
  EXPECT_EQ(skin_error([](RawSkin& r) { r.vertex_weights[3] = -0.5F; }), "vertex 1 influence 1: weight -0.5 is negative");
  EXPECT_EQ(skin_error([](RawSkin& r) { r.vertex_weights[2] = std::nanf(""); }), "vertex 1 influence 0: weight is not finite");
  EXPECT_EQ(skin_error([](RawSkin& r) { r.vertex_weights[4] = r.vertex_weights[5] = 0.0F; }),
            "vertex 2 influence 0: every weight of the vertex is zero");
  EXPECT_EQ(skin_error([](RawSkin& r) { r.vertex_joints[11] = 2; }), "vertex 5 influence 1: joint 2 is past the skin's 2 joints");
  EXPECT_EQ(skin_error([](RawSkin& r) { r.inverse_bind[1] = glm::mat4(0.0F); }).rfind("inverse bind matrix 1: not invertible", 0), 0u);
  EXPECT_EQ(skin_error([](RawSkin& r) { r.joints[1] = 5; }), "joints[1]: skeleton joint 5 is out of range (the skeleton has 2)");
  EXPECT_EQ(skin_error([](RawSkin& r) { r.influence_sources = {"attributes.WEIGHTS_0 (accessor 4)"}; r.vertex_weights[1] = -1.0F; }),
            "attributes.WEIGHTS_0 (accessor 4): vertex 0 influence 1: weight -1 is negative");
  EXPECT_EQ(skin_error([](RawSkin&) {}), "(built)");
}

TEST(Skin, NormalisesWeightsAndPadsToFourInfluences) {
  RawSkin raw = bar(3);
  for (float& w : raw.vertex_weights) w *= 4.0F;  // sums of 4: normalised back to 1
  const Skin s = Skin::build(raw, 2).value();
  EXPECT_EQ(s.influences(), 4);
  for (std::size_t v = 0; v < s.vertex_count(); ++v) {
    float sum = 0.0F;
    for (int k = 0; k < 4; ++k) sum += s.vertex_weights()[v * 4 + static_cast<std::size_t>(k)];
    EXPECT_NEAR(sum, 1.0F, 1e-6F);
  }
}

struct Bent {
  std::vector<float> positions, normals;
};

// The bar with joint 1 (at x = 1) turned by `angle` about `axis` and then scaled by `scale`.
Bent bend(const Skin& s, SkinningMethod method, float angle, glm::vec3 axis, glm::vec3 scale = glm::vec3(1.0F), TaskSystem* tasks = nullptr) {
  const glm::mat4 model[] = {glm::mat4(1.0F), glm::translate(glm::mat4(1.0F), glm::vec3(1, 0, 0)) * glm::rotate(glm::mat4(1.0F), angle, axis) *
                                                 glm::scale(glm::mat4(1.0F), scale)};
  std::vector<glm::mat4> m(2);
  skinning_matrices(s, model, m);
  Bent b{std::vector<float>(3 * s.vertex_count()), std::vector<float>(3 * s.vertex_count())};
  skin_vertices(s, method, m, b.positions, b.normals, tasks);
  return b;
}

TEST(Skinning, RigidVerticesFollowTheirJointExactlyByBothMethods) {
  const Skin s = Skin::build(bar(9), 2).value();
  for (SkinningMethod method : {SkinningMethod::LinearBlend, SkinningMethod::DualQuaternionKavan2007}) {
    const Bent b = bend(s, method, 1.2F, glm::vec3(0, 0, 1));
    // Last vertices (x = 2) belong to joint 1 alone: (1, 0) + R (1, y).
    const std::size_t v = s.vertex_count() - 1;  // y = +0.1
    const glm::vec3 expected = glm::vec3(1, 0, 0) + glm::vec3(glm::rotate(glm::mat4(1.0F), 1.2F, glm::vec3(0, 0, 1)) * glm::vec4(1, 0.1F, 0, 1));
    EXPECT_NEAR(b.positions[3 * v], expected.x, 1e-5F);
    EXPECT_NEAR(b.positions[3 * v + 1], expected.y, 1e-5F);
    // First vertices (x = 0) do not move.
    EXPECT_NEAR(b.positions[0], 0.0F, 1e-6F);
    EXPECT_NEAR(b.positions[1], -0.1F, 1e-6F);
    // Normals stay unit length.
    for (std::size_t i = 0; i < s.vertex_count(); ++i) {
      EXPECT_NEAR(glm::length(glm::vec3(b.normals[3 * i], b.normals[3 * i + 1], b.normals[3 * i + 2])), 1.0F, 1e-5F);
    }
  }
}

TEST(Skinning, DualQuaternionsKeepATwistedBarsThicknessWhereLinearBlendingCollapsesIt) {
  // Twisting joint 1 by 180 degrees about the bar's axis: halfway through the blend, linear blending
  // averages y and -y to nothing (the candy wrapper); dual quaternions rotate by 90 degrees instead.
  const Skin s = Skin::build(bar(9), 2).value();
  const Bent lbs = bend(s, SkinningMethod::LinearBlend, 3.14159F, glm::vec3(1, 0, 0));
  const Bent dqs = bend(s, SkinningMethod::DualQuaternionKavan2007, 3.14159F, glm::vec3(1, 0, 0));
  const std::size_t mid = 8;  // x = 1, weights 0.5 and 0.5, y = -0.1
  const auto radius = [&](const Bent& b, std::size_t v) { return std::hypot(b.positions[3 * v + 1], b.positions[3 * v + 2]); };
  EXPECT_LT(radius(lbs, mid), 1e-3F);
  EXPECT_NEAR(radius(dqs, mid), 0.1F, 1e-4F);
}

TEST(Skinning, DualQuaternionsWithScaledJointsTakeTheStretchFirst) {
  // A joint scaled by 2 along x with no rotation: every vertex it owns alone lands where the matrix
  // puts it, exactly as by linear blending.
  const Skin s = Skin::build(bar(9), 2).value();
  const Bent lbs = bend(s, SkinningMethod::LinearBlend, 0.6F, glm::vec3(0, 1, 0), glm::vec3(2, 1, 0.5F));
  const Bent dqs = bend(s, SkinningMethod::DualQuaternionKavan2007, 0.6F, glm::vec3(0, 1, 0), glm::vec3(2, 1, 0.5F));
  for (std::size_t v = s.vertex_count() - 2; v < s.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(dqs.positions[3 * v + static_cast<std::size_t>(c)], lbs.positions[3 * v + static_cast<std::size_t>(c)], 1e-5F);
  for (std::size_t i = 0; i < s.vertex_count(); ++i)
    EXPECT_NEAR(glm::length(glm::vec3(dqs.normals[3 * i], dqs.normals[3 * i + 1], dqs.normals[3 * i + 2])), 1.0F, 1e-5F);
}

TEST(Skinning, GivesTheSameBitsOnOneAndTwoThreads) {
  RawSkin raw = bar(20000);
  const Skin s = Skin::build(raw, 2).value();
  TaskSystem two(2);
  for (SkinningMethod method : {SkinningMethod::LinearBlend, SkinningMethod::DualQuaternionKavan2007}) {
    const Bent one = bend(s, method, 0.8F, glm::vec3(0, 0, 1));
    const Bent threaded = bend(s, method, 0.8F, glm::vec3(0, 0, 1), glm::vec3(1.0F), &two);
    EXPECT_EQ(std::memcmp(one.positions.data(), threaded.positions.data(), one.positions.size() * 4), 0);
    EXPECT_EQ(std::memcmp(one.normals.data(), threaded.normals.data(), one.normals.size() * 4), 0);
  }
}

TEST(Skinning, EightAndMoreInfluencesMatchTheSameWeightsAsFour) {
  // The same skin with its two influences spread over 8 and over 12 (zeros added): identical results.
  RawSkin four = bar(7);
  const Skin s4 = Skin::build(four, 2).value();
  for (int per : {8, 12}) {
    RawSkin wide = four;
    wide.influences = per;
    wide.vertex_joints.clear();
    wide.vertex_weights.clear();
    for (std::size_t v = 0; v < four.positions.size(); ++v) {
      for (int k = 0; k < per; ++k) {
        wide.vertex_joints.push_back(k < 2 ? four.vertex_joints[2 * v + static_cast<std::size_t>(k)] : 0u);
        wide.vertex_weights.push_back(k < 2 ? four.vertex_weights[2 * v + static_cast<std::size_t>(k)] : 0.0F);
      }
    }
    const Skin sw = Skin::build(wide, 2).value();
    EXPECT_EQ(sw.influences(), per);
    const Bent a = bend(s4, SkinningMethod::LinearBlend, 0.9F, glm::vec3(0, 0, 1));
    const Bent b = bend(sw, SkinningMethod::LinearBlend, 0.9F, glm::vec3(0, 0, 1));
    for (std::size_t i = 0; i < a.positions.size(); ++i) EXPECT_NEAR(a.positions[i], b.positions[i], 1e-6F);
  }
}

// A copy of a sample model with its JSON edited (and a byte patch on a .bin), in a temporary folder.
std::string broken_copy(const std::string& model, const std::function<void(nlohmann::json&)>& edit,
                        const std::function<void(nlohmann::json&, std::vector<char>&)>& patch = {}) {
  const std::string dir = ::testing::TempDir() + "kinema_skin_" + model;
  std::filesystem::create_directories(dir);
  nlohmann::json j = read_json(kData + model + "/" + model + ".gltf");
  const std::string bin = j["buffers"][0]["uri"];
  std::ifstream in(kData + model + "/" + bin, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  edit(j);
  if (patch) patch(j, bytes);
  std::ofstream(dir + "/" + bin, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::ofstream(dir + "/" + model + ".gltf") << j.dump();
  return dir + "/" + model + ".gltf";
}

std::string character_error(const std::function<void(nlohmann::json&)>& edit,
                            const std::function<void(nlohmann::json&, std::vector<char>&)>& patch = {}) {
  const std::string path = broken_copy("RiggedSimple", edit, patch);
  auto c = read_gltf_character(path);
  return c ? std::string("(read)") : c.error().message.substr(path.size() + 2);
}

TEST(GltfCharacter, NamesTheAccessorOfAMalformedSkin) {
  EXPECT_EQ(character_error([](nlohmann::json&) {}), "(read)");
  // One joint fewer: vertices that name joint 1 point past the skin.
  EXPECT_EQ(character_error([](nlohmann::json& j) {
              j["skins"][0]["joints"] = {3};
              j["accessors"][j["skins"][0]["inverseBindMatrices"].get<int>()]["count"] = 1;
            }).rfind("meshes[0].primitives[0]: attributes.JOINTS_0/WEIGHTS_0 (accessors 1, 4): vertex ", 0),
            0u);
  // Inverse bind matrices without a buffer view are all zero: not invertible.
  EXPECT_EQ(character_error([](nlohmann::json& j) { j["accessors"][j["skins"][0]["inverseBindMatrices"].get<int>()].erase("bufferView"); }),
            "skins[0].inverseBindMatrices (accessor 9): inverse bind matrix 0: not invertible (determinant 0)");
  // Weights without a buffer view are all zero.
  EXPECT_EQ(character_error([](nlohmann::json& j) { j["accessors"][4].erase("bufferView"); }),
            "meshes[0].primitives[0]: attributes.JOINTS_0/WEIGHTS_0 (accessors 1, 4): vertex 0 influence 0: every weight of the vertex is zero");
  // A negative weight written into the .bin.
  const std::string negative = character_error([](nlohmann::json&) {}, [](nlohmann::json& j, std::vector<char>& bytes) {
    const auto& acc = j["accessors"][4];
    const auto& view = j["bufferViews"][acc["bufferView"].get<int>()];
    const std::size_t at = view.value("byteOffset", 0u) + acc.value("byteOffset", 0u) + 16 * 3;  // vertex 3, influence 0
    const float w = -0.25F;
    std::memcpy(bytes.data() + at, &w, 4);
  });
  EXPECT_EQ(negative, "meshes[0].primitives[0]: attributes.JOINTS_0/WEIGHTS_0 (accessors 1, 4): vertex 3 influence 0: weight -0.25 is negative");
  // Joint indices must be unsigned integers.
  const std::string float_joints = character_error([](nlohmann::json& j) { j["accessors"][1]["componentType"] = 5126; });
  EXPECT_NE(float_joints.find("attributes.JOINTS_0: accessor 1: expected unsigned byte"), std::string::npos) << float_joints;
}

}  // namespace
}  // namespace kinema::skeleton

namespace kinema::skeleton {
namespace {

// Skins round-trip: a skinned file written back by anim::write_gltf (here: gltf_bytes, in memory) and
// read again gives the same skeleton, skins and clips, so the same posed vertices within float
// rounding (rotation keys are written normalised, as Kinema samples them, and normalised again when
// read, which moves their last bits).
TEST(GltfCharacter, SkinsRoundTripThroughGltfExport) {
  for (const std::string model : {"SimpleSkin", "RiggedSimple", "CesiumMan"}) {
    auto file = anim::read_gltf(kData + model + "/" + model + ".gltf");
    ASSERT_TRUE(file) << file.error().message;
    for (const bool binary : {false, true}) {
      anim::GltfExportOptions options;
      options.binary = binary;
      auto bytes = anim::gltf_bytes(*file, options);
      ASSERT_TRUE(bytes) << bytes.error().message;
      const std::span<const std::uint8_t> data(reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size());
      auto again = anim::read_gltf_from_memory(binary ? model + ".glb" : model + ".gltf", data);
      ASSERT_TRUE(again) << again.error().message;
      ASSERT_EQ(again->nodes.size(), file->nodes.size()) << model;
      ASSERT_EQ(again->skins.size(), file->skins.size()) << model;
      ASSERT_EQ(again->skinned_primitives.size(), file->skinned_primitives.size()) << model;
      auto a = character_from_gltf(*file, model);
      auto b = character_from_gltf(*again, model);
      ASSERT_TRUE(a && b);
      ASSERT_EQ(a->skeleton.joint_count(), b->skeleton.joint_count());
      for (std::size_t j = 0; j < a->skeleton.joint_count(); ++j) EXPECT_EQ(a->skeleton.names()[j], b->skeleton.names()[j]);
      ASSERT_EQ(a->clips.size(), b->clips.size());
      ASSERT_EQ(a->meshes.size(), b->meshes.size());
      Pose pa = a->skeleton.rest_pose(), pb = b->skeleton.rest_pose();
      std::vector<glm::mat4> wa(a->skeleton.joint_count()), wb(wa.size());
      ClipSampler sa(a->skeleton, a->clips[0]), sb(b->skeleton, b->clips[0]);
      const double d = a->clips[0].duration();
      for (const double t : {0.0, 0.31 * d, 0.5 * d, 0.77 * d, d}) {
        sa.sample(t, pa);
        sb.sample(t, pb);
        local_to_model(a->skeleton, pa, wa);
        local_to_model(b->skeleton, pb, wb);
        for (std::size_t m = 0; m < a->meshes.size(); ++m) {
          const Skin& ka = a->meshes[m].skin;
          const Skin& kb = b->meshes[m].skin;
          ASSERT_EQ(ka.vertex_count(), kb.vertex_count());
          std::vector<glm::mat4> ma(ka.joint_count()), mb(kb.joint_count());
          skinning_matrices(ka, wa, ma);
          skinning_matrices(kb, wb, mb);
          std::vector<float> va(3 * ka.vertex_count()), vb(va.size());
          skin_vertices(ka, SkinningMethod::LinearBlend, ma, va);
          skin_vertices(kb, SkinningMethod::LinearBlend, mb, vb);
          float worst = 0.0F, size = 0.0F;
          for (std::size_t i = 0; i < va.size(); ++i) {
            worst = std::max(worst, std::abs(va[i] - vb[i]));
            size = std::max(size, std::abs(va[i]));
          }
          ASSERT_LE(worst, 1e-6F * size) << model << (binary ? " .glb" : " .gltf") << " mesh " << m << " at t = " << t;
        }
      }
    }
  }
}

}  // namespace
}  // namespace kinema::skeleton
