// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/morph/blend_shapes.h"

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kinema/anim/gltf.h"
#include "kinema/core/task.h"

using namespace kinema;
using namespace kinema::morph;

namespace blend_shape_tests {  // (named: the unity build puts the module's tests together)

const std::string kFace = KINEMA_SHARED_DATA_DIR "/face/";

const anim::GltfAnimations& ict_file() {
  static const anim::GltfAnimations f = anim::read_gltf(kFace + "ICTFace.glb").value();
  return f;
}

const BlendShapeSet& ict() {
  static const BlendShapeSet s = BlendShapeSet::build(blend_shapes_from_gltf(ict_file().morph_primitives.at(0), "ICTFace.glb").value()).value();
  return s;
}

// The ICT face as its SOURCES.txt and ICTFace.json describe it: 24 591 vertices, 48 836 triangles,
// the 53 expression shapes in the JSON's order, read from sparse accessors.
TEST(BlendShapes, ReadsTheIctFaceFromItsGlb) {
  ASSERT_EQ(ict_file().morph_primitives.size(), 1U);
  const BlendShapeSet& face = ict();
  EXPECT_EQ(face.vertex_count(), 24591U);
  EXPECT_EQ(face.triangles().size(), 3U * 48836U);
  std::ifstream in(kFace + "ICTFace.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(face.shape_count(), j["expressions"].size());
  for (std::size_t i = 0; i < face.shape_count(); ++i) EXPECT_EQ(face.name(i), j["expressions"][i].get<std::string>());
  EXPECT_EQ(face.find("jawOpen"), 26);
  EXPECT_EQ(face.find("tongueOut"), -1);
  // The file's sparse accessors hold 485 607 displaced vertices in all: every one is stored (dense
  // blocks store their unmoved slots too).
  std::size_t moved = 0;
  for (const auto& t : ict_file().morph_primitives[0].position_targets) {
    for (std::size_t v = 0; 3 * v < t.size(); ++v) moved += t[3 * v] != 0.0F || t[3 * v + 1] != 0.0F || t[3 * v + 2] != 0.0F ? 1 : 0;
  }
  EXPECT_EQ(moved, 485607U);
  EXPECT_GE(face.stored_displacements(), moved);
}

// Evaluation is the delta formula neutral + sum w_j d_j (to float rounding: the dense blocks' shapes
// are added before the sparse ones'), and the same bits on one thread and on two.
TEST(BlendShapes, EvaluationIsTheDeltaFormula) {
  const BlendShapeSet& face = ict();
  const anim::GltfMorphPrimitive& p = ict_file().morph_primitives[0];
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(0.0F, 1.0F);
  TaskSystem two(2);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<float> w(face.shape_count());
    for (float& x : w) x = trial == 0 ? 1.0F : (uniform(rng) < 0.3F ? 0.0F : uniform(rng));
    std::vector<float> want(p.positions);
    for (std::size_t t = 0; t < w.size(); ++t) {
      if (w[t] == 0.0F) continue;
      for (std::size_t i = 0; i < want.size(); ++i) want[i] += w[t] * p.position_targets[t][i];
    }
    std::vector<float> got(want.size()), got2(want.size());
    face.evaluate(w, got);
    face.evaluate(w, got2, {}, &two);
    float worst = 0.0F;
    std::size_t differ2 = 0;
    for (std::size_t i = 0; i < want.size(); ++i) {
      worst = std::max(worst, std::abs(got[i] - want[i]));
      differ2 += got2[i] != got[i] ? 1 : 0;
    }
    EXPECT_LT(worst, 4e-7F) << "trial " << trial;  // a float step is 1.5e-8 m at the face; 53 additions
    EXPECT_EQ(differ2, 0U) << "trial " << trial;
  }
}

// One vertex, one shape reached at (0, 1, 0) by an in-between at 0.5 and at (1, 1, 0) at full weight:
// linear between them (Lewis et al. 2014, section 4.4), the segments extended beyond 0 and 1.
TEST(BlendShapes, InBetweensInterpolateLinearlyBetweenTheirWeights) {
  RawBlendShapes raw;
  raw.positions = {0, 0, 0};
  RawShape s;
  s.name = "reach";
  s.positions = {1, 1, 0};
  s.in_betweens.push_back({0.5F, {0, 1, 0}, {}});
  raw.shapes.push_back(s);
  const BlendShapeSet set = BlendShapeSet::build(raw).value();
  EXPECT_EQ(set.displacement_sets(), 2U);
  const auto at = [&](float w) {
    std::vector<float> p(3);
    set.evaluate(std::vector<float>{w}, p);
    return p;
  };
  const std::vector<std::pair<float, std::vector<float>>> cases = {
      {0.0F, {0, 0, 0}}, {0.25F, {0, 0.5F, 0}}, {0.5F, {0, 1, 0}}, {0.75F, {0.5F, 1, 0}}, {1.0F, {1, 1, 0}}, {1.5F, {2, 1, 0}}, {-0.5F, {0, -1, 0}}};
  for (const auto& [w, want] : cases) {
    const auto got = at(w);
    const float tolerance = 1e-6F;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[static_cast<std::size_t>(c)], want[static_cast<std::size_t>(c)], tolerance) << "weight " << w;
  }
}

// A corrective moves by the product of its drivers' weights, whatever weight it is given itself.
TEST(BlendShapes, CorrectivesFollowTheProductOfTheirDrivers) {
  RawBlendShapes raw;
  raw.positions = {0, 0, 0, 1, 0, 0};
  const auto shape = [](const char* name, std::vector<float> d, std::vector<int> drivers = {}) {
    RawShape s;
    s.name = name;
    s.positions = std::move(d);
    s.drivers = std::move(drivers);
    return s;
  };
  raw.shapes = {shape("jawOpen", {0, -1, 0, 0, 0, 0}), shape("smile", {0, 0, 0, 0, 1, 0}), shape("jawOpen_smile", {0, 0, 1, 0, 0, 1}, {0, 1})};
  const BlendShapeSet set = BlendShapeSet::build(raw).value();
  EXPECT_TRUE(set.is_corrective(2));
  std::vector<float> p(6);
  set.evaluate(std::vector<float>{0.5F, 0.4F, 0.9F}, p);
  const std::vector<float> want = {0, -0.5F, 0.2F, 1, 0.4F, 0.2F};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(p[i], want[i], 1e-6F) << i;
}

TEST(BlendShapes, BadInputNamesTheShapeAndField) {
  RawBlendShapes base;
  base.positions = {0, 0, 0, 1, 0, 0};
  RawShape s;
  s.name = "a";
  s.positions = {0, 1, 0, 0, 1, 0};
  base.shapes = {s};
  const auto error = [&](const std::function<void(RawBlendShapes&)>& edit) {
    RawBlendShapes raw = base;
    edit(raw);
    auto r = BlendShapeSet::build(raw);
    return r ? std::string("(built)") : r.error().message;
  };
  EXPECT_EQ(error([](RawBlendShapes&) {}), "(built)");
  EXPECT_EQ(error([](RawBlendShapes& r) { r.shapes[0].positions.pop_back(); }), "shapes[0] (a): positions has 5 values for 2 vertices (3 each)");
  EXPECT_EQ(error([](RawBlendShapes& r) { r.shapes[0].positions[4] = std::nanf(""); }), "shapes[0] (a): positions: value 4 (vertex 1) is not finite");
  EXPECT_EQ(error([](RawBlendShapes& r) { r.shapes.push_back(r.shapes[0]); }), "shapes[1] (a): the name is used by shapes[0] too");
  EXPECT_EQ(error([](RawBlendShapes& r) { r.shapes[0].in_betweens.push_back({1.2F, r.shapes[0].positions, {}}); }).rfind("shapes[0] (a): in_betweens[0]: weight 1.2", 0), 0U);
  EXPECT_EQ(error([](RawBlendShapes& r) { r.shapes[0].drivers = {3}; }), "shapes[0] (a): drivers[0]: shape 3 does not exist");
  EXPECT_EQ(error([](RawBlendShapes& r) {
              r.shapes.push_back(r.shapes[0]);
              r.shapes[1].name = "b";
              r.shapes[1].drivers = {0};
              r.shapes.push_back(r.shapes[1]);
              r.shapes[2].name = "c";
              r.shapes[2].drivers = {1};
            }),
            "shapes[2] (c): drivers[0]: shape 1 is a corrective itself");
  EXPECT_EQ(error([](RawBlendShapes& r) { r.triangles = {0, 1, 2}; }), "triangles[2]: vertex 2 of 2");
}

// Without normal displacements, normals come from the evaluated triangles: a unit square folded along
// its diagonal by a shape that lifts one corner.
TEST(BlendShapes, NormalsFollowTheEvaluatedTriangles) {
  RawBlendShapes raw;
  raw.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  raw.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  raw.triangles = {0, 1, 2, 0, 2, 3};
  RawShape lift;
  lift.name = "lift";
  lift.positions = {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0};  // corner 1 up by 1
  raw.shapes = {lift};
  const BlendShapeSet set = BlendShapeSet::build(raw).value();
  std::vector<float> p(12), n(12);
  set.evaluate(std::vector<float>{1.0F}, p, n);
  // Triangle 0 (0, 1, 2): (1, 0, 1) x (1, 1, 0) = (-1, 1, 1); triangle 1 (0, 2, 3) stays (0, 0, 1).
  const float r3 = 1.0F / std::sqrt(3.0F);
  ASSERT_EQ(p[5], 1.0F);
  EXPECT_NEAR(n[3], -r3, 1e-6F);  // vertex 1: triangle 0 alone
  EXPECT_NEAR(n[4], r3, 1e-6F);
  EXPECT_NEAR(n[5], r3, 1e-6F);
  EXPECT_NEAR(n[11], 1.0F, 1e-6F);  // vertex 3: triangle 1 alone
  // Vertex 0: both, weighted by their areas (the cross products' lengths): (-1, 1, 2) / sqrt 6.
  const float r6 = 1.0F / std::sqrt(6.0F);
  EXPECT_NEAR(n[0], -r6, 1e-6F);
  EXPECT_NEAR(n[1], r6, 1e-6F);
  EXPECT_NEAR(n[2], 2.0F * r6, 1e-6F);
}

}  // namespace blend_shape_tests
