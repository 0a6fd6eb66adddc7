// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/skeleton.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "kinema/core/random.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {
namespace {

anim::RawKey key(double t, std::vector<double> value) {
  anim::RawKey k;
  k.time = t;
  k.value = std::move(value);
  return k;
}

RawJoint joint(std::string name, int parent, glm::vec3 t = glm::vec3(0.0F), glm::quat q = glm::quat(1, 0, 0, 0)) {
  RawJoint j;
  j.name = std::move(name);
  j.parent = parent;
  j.rest.translation = t;
  j.rest.rotation = q;
  return j;
}

std::string error_of(const RawSkeleton& raw) {
  auto s = Skeleton::build(raw);
  return s ? std::string("(built)") : s.error().message;
}

TEST(Skeleton, PutsJointsInDepthFirstOrderWithParentsFirst) {
  RawSkeleton raw;
  raw.joints = {joint("hand", 2), joint("root", -1), joint("arm", 1), joint("leg", 1), joint("foot", 3)};
  auto s = Skeleton::build(raw);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->joint_count(), 5u);
  const std::vector<std::string> names(s->names().begin(), s->names().end());
  EXPECT_EQ(names, (std::vector<std::string>{"root", "arm", "hand", "leg", "foot"}));
  const std::vector<int> parents(s->parents().begin(), s->parents().end());
  EXPECT_EQ(parents, (std::vector<int>{-1, 0, 1, 0, 3}));
  EXPECT_EQ(s->subtree_end(0), 5);
  EXPECT_EQ(s->subtree_end(1), 3);
  EXPECT_EQ(s->subtree_end(2), 3);
  EXPECT_EQ(s->subtree_end(3), 5);
  EXPECT_EQ(s->raw_index()[2], 0);
  EXPECT_EQ(s->find("leg"), 3);
  EXPECT_EQ(s->find("tail"), -1);
}

TEST(Skeleton, NamesTheJointOfEveryError) {
  RawSkeleton out_of_range;
  out_of_range.joints = {joint("root", -1), joint("hand_L", 9)};
  EXPECT_EQ(error_of(out_of_range), "joints[1] (hand_L): parent 9 is out of range (the skeleton has 2 joints; -1 for a root)");
  RawSkeleton duplicate;
  duplicate.joints = {joint("root", -1), joint("spine", 0), joint("spine", 1)};
  EXPECT_EQ(error_of(duplicate), "joints[2] (spine): the name \"spine\" is also joints[1]'s");
  RawSkeleton cycle;
  cycle.joints = {joint("root", -1), joint("a", 2), joint("b", 1)};
  EXPECT_NE(error_of(cycle).find("its parents form a cycle"), std::string::npos) << error_of(cycle);
  EXPECT_NE(error_of(cycle).find("joints[1] (a)"), std::string::npos) << error_of(cycle);
  RawSkeleton self;
  self.joints = {joint("root", 0)};
  EXPECT_NE(error_of(self).find("joints[0] (root): its parents form a cycle"), std::string::npos) << error_of(self);
  RawSkeleton nan;
  nan.joints = {joint("root", -1, glm::vec3(0.0F, std::nanf(""), 0.0F))};
  EXPECT_EQ(error_of(nan), "joints[0] (root): rest translation is not finite");
  RawSkeleton zero_rotation;
  zero_rotation.joints = {joint("root", -1, glm::vec3(0.0F), glm::quat(0, 0, 0, 0))};
  EXPECT_EQ(error_of(zero_rotation), "joints[0] (root): rest rotation is not a finite, non-zero quaternion");
}

// A random tree of n joints with random rest transforms (some scaled), parents before children.
Skeleton random_skeleton(Pcg32& rng, int n) {
  RawSkeleton raw;
  for (int i = 0; i < n; ++i) {
    const int parent = i == 0 ? -1 : static_cast<int>(rng.bounded(static_cast<std::uint32_t>(i)));
    glm::quat q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    std::string name = "j";  // (not "j" + std::to_string(i): GCC 12's false -Wrestrict at -O3, its bug 105329)
    name += std::to_string(i);
    RawJoint j = joint(name, parent, glm::vec3(rng.uniform(-1, 1), rng.uniform(0, 1), rng.uniform(-1, 1)), q);
    j.rest.scale = glm::vec3(rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.5));
    raw.joints.push_back(j);
  }
  return Skeleton::build(raw).value();
}

float max_difference(const glm::mat4& a, const glm::mat4& b) {
  float d = 0.0F;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

TEST(LocalToModel, MultipliesEachJointByItsParentsModelMatrix) {
  Pcg32 rng(7);
  const Skeleton s = random_skeleton(rng, 40);
  std::vector<glm::mat4> model(s.joint_count());
  const glm::mat4 root = glm::translate(glm::mat4(1.0F), glm::vec3(1, 2, 3));
  local_to_model(s, s.rest_pose(), model, root);
  for (std::size_t i = 0; i < s.joint_count(); ++i) {
    // The same product by glm's general matrices, joint by joint up to the root.
    glm::mat4 expected(1.0F);
    for (int k = static_cast<int>(i); k >= 0; k = s.parents()[static_cast<std::size_t>(k)]) {
      const JointTransform t = s.rest_pose().joint(static_cast<std::size_t>(k));
      expected = glm::translate(glm::mat4(1.0F), t.translation) * glm::mat4_cast(t.rotation) * glm::scale(glm::mat4(1.0F), t.scale) * expected;
    }
    expected = root * expected;
    EXPECT_LT(max_difference(model[i], expected), 2e-5F) << "joint " << i;
  }
}

TEST(LocalToModel, FromOneJointUpdatesItsSubtreeOnly) {
  Pcg32 rng(11);
  const Skeleton s = random_skeleton(rng, 30);
  Pose pose = s.rest_pose();
  std::vector<glm::mat4> model(s.joint_count()), full(s.joint_count());
  local_to_model(s, pose, model);
  const int from = 5;
  pose.rotation[from] = glm::angleAxis(0.7F, glm::vec3(0, 0, 1)) * pose.rotation[from];
  std::vector<glm::mat4> before = model;
  local_to_model(s, pose, from, model);
  local_to_model(s, pose, full);
  for (std::size_t i = 0; i < s.joint_count(); ++i) {
    EXPECT_EQ(max_difference(model[i], full[i]), 0.0F) << "joint " << i;
    const bool inside = static_cast<int>(i) >= from && static_cast<int>(i) < s.subtree_end(from);
    if (!inside) {
      EXPECT_EQ(max_difference(model[i], before[i]), 0.0F) << "joint " << i << " outside the subtree moved";
    }
  }
  EXPECT_GT(max_difference(model[static_cast<std::size_t>(from)], before[static_cast<std::size_t>(from)]), 0.01F);
}

TEST(ModelToLocal, InvertsLocalToModel) {
  Pcg32 rng(3);
  const Skeleton s = random_skeleton(rng, 25);
  std::vector<glm::mat4> model(s.joint_count()), again(s.joint_count());
  // Uniform scales only: a non-uniform scale under a rotated child makes shear, which TRS cannot hold.
  Pose pose = s.rest_pose();
  for (auto& sc : pose.scale) sc = glm::vec3(sc.x);
  local_to_model(s, pose, model);
  Pose back;
  model_to_local(s, model, back);
  local_to_model(s, back, again);
  for (std::size_t i = 0; i < s.joint_count(); ++i) {
    EXPECT_LT(glm::length(back.translation[i] - pose.translation[i]), 2e-4F) << i;
    EXPECT_GT(std::abs(glm::dot(back.rotation[i], pose.rotation[i])), 1.0F - 1e-5F) << i;
    EXPECT_LT(glm::length(back.scale[i] - pose.scale[i]), 2e-4F) << i;
    EXPECT_LT(max_difference(model[i], again[i]), 2e-4F) << i;
  }
}

TEST(Blend, WeighsLayersAndFillsWithTheRestPose) {
  RawSkeleton raw;
  raw.joints = {joint("root", -1), joint("arm", 0, glm::vec3(1, 0, 0))};
  const Skeleton s = Skeleton::build(raw).value();
  Pose a = s.rest_pose(), b = s.rest_pose();
  a.translation[1] = glm::vec3(2, 0, 0);
  b.translation[1] = glm::vec3(4, 0, 0);
  a.rotation[1] = glm::angleAxis(0.0F, glm::vec3(0, 0, 1));
  // -q for the same rotation: blending must take the short way, not cancel out.
  b.rotation[1] = -glm::angleAxis(1.0F, glm::vec3(0, 0, 1));
  Pose out;
  const BlendLayer both[] = {{&a, 0.5F, {}}, {&b, 0.5F, {}}};
  blend(s, both, out);
  EXPECT_FLOAT_EQ(out.translation[1].x, 3.0F);
  EXPECT_NEAR(glm::angle(out.rotation[1]), 0.5F, 1e-5F);
  // Weight 0.25 alone: a quarter of the way from the rest pose (x = 1) to a (x = 2).
  const BlendLayer quarter[] = {{&a, 0.25F, {}}};
  blend(s, quarter, out);
  EXPECT_FLOAT_EQ(out.translation[1].x, 1.25F);
  // A mask: joint 1 takes b fully, joint 0 nothing of it.
  const float mask[] = {0.0F, 1.0F};
  const BlendLayer masked[] = {{&b, 1.0F, mask}};
  b.translation[0] = glm::vec3(0, 9, 0);
  blend(s, masked, out);
  EXPECT_FLOAT_EQ(out.translation[0].y, 0.0F);
  EXPECT_FLOAT_EQ(out.translation[1].x, 4.0F);
}

TEST(ClipBinding, WritesAClipsTracksIntoTheirJoints) {
  RawSkeleton raw;
  raw.joints = {joint("root", -1), joint("arm", 0, glm::vec3(1, 0, 0))};
  const Skeleton s = Skeleton::build(raw).value();
  anim::RawClip clip;
  clip.name = "wave";
  anim::RawChannel rot;
  rot.target = anim::Target{"arm", -1, "rotation"};
  rot.track.type = anim::ValueType::Rotation;
  const glm::quat q1 = glm::angleAxis(1.0F, glm::vec3(0, 0, 1));
  rot.track.keys = {key(0.0, {0, 0, 0, 1}), key(1.0, {q1.x, q1.y, q1.z, q1.w})};
  anim::RawChannel other;
  other.target = anim::Target{"tail", -1, "translation"};
  other.track.type = anim::ValueType::Vec3;
  other.track.keys = {key(0.0, {0, 0, 0})};
  clip.channels = {rot, other};
  const anim::Clip built = anim::Clip::build(clip).value();
  ClipSampler sampler(s, built);
  EXPECT_EQ(sampler.binding().bound_count(), 1u);
  ASSERT_EQ(sampler.binding().unbound().size(), 1u);
  EXPECT_EQ(sampler.binding().unbound()[0].node, "tail");
  Pose pose;
  sampler.sample(0.5, pose);
  EXPECT_NEAR(glm::angle(pose.rotation[1]), 0.5F, 1e-5F);
  EXPECT_EQ(pose.translation[1], glm::vec3(1, 0, 0));  // from the rest pose
  // Through a mixer: two layers of the same clip at different times, half and half.
  anim::Mixer mixer;
  const int l0 = mixer.add(built, 0.5).value();
  const int l1 = mixer.add(built, 0.5).value();
  mixer.player(l0).seek(0.2);
  mixer.player(l1).seek(0.6);
  mixer.evaluate();
  const ClipBinding binding = ClipBinding::bind(s, mixer);
  Pose mixed = s.rest_pose();
  binding.apply(mixer.pose(), mixed);
  EXPECT_NEAR(glm::angle(mixed.rotation[1]), 0.4F, 1e-3F);
}

}  // namespace
}  // namespace kinema::skeleton
