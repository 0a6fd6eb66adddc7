// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/retarget.h"

#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "kinema/core/file.h"
#include "kinema/mocap/bvh.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/pose.h"

using namespace kinema;
using namespace kinema::mocap;
using HB = HumanBone;

namespace retarget_tests {  // (named: the unity build puts this file beside bvh_test.cpp)

const std::string kData = KINEMA_SHARED_DATA_DIR;
const std::string kRiggedFigureMap = KINEMA_SOURCE_DIR "/scenes/mocap/riggedfigure.bone-map.json";

const MotionCapture& cmu() {
  static const MotionCapture m = to_motion_capture(read_bvh(kData + "/bvh/cmu_01_01.bvh").value()).value();
  return m;
}

const skeleton::Character& rigged_figure() {
  static const skeleton::Character c = skeleton::read_gltf_character(kData + "/gltf/RiggedFigure/RiggedFigure.gltf").value();
  return c;
}

std::vector<glm::mat4> model_of(const skeleton::Skeleton& s, const skeleton::Pose& pose) {
  std::vector<glm::mat4> m(s.joint_count());
  skeleton::local_to_model(s, pose, m);
  return m;
}

glm::vec3 at(const std::vector<glm::mat4>& m, int j) { return glm::vec3(m[static_cast<std::size_t>(j)][3]); }

// CMU 01_01's skeleton and RiggedFigure's, with their maps (the CMU preset, the shipped JSON).
struct CmuOnFigure {
  const skeleton::Skeleton& s = cmu().skeleton;
  const skeleton::Skeleton& t = rigged_figure().skeleton;
  BoneMap sm = preset_bone_map(cmu().skeleton, BoneMapPreset::Cmu);
  BoneMap tm = read_bone_map_file(kRiggedFigureMap, rigged_figure().skeleton).value();
};

TEST(BoneMap, CmuPresetMapsEveryBone) {
  const BoneMap m = preset_bone_map(cmu().skeleton, BoneMapPreset::Cmu);
  EXPECT_EQ(m.mapped(), kHumanBoneCount);
  EXPECT_EQ(cmu().skeleton.names()[static_cast<std::size_t>(m[HB::LeftLowerLeg])], "LeftLeg");
  // The guess takes the preset that knows the skeleton.
  EXPECT_EQ(guess_bone_map(cmu().skeleton).joint, m.joint);
}

// RiggedFigure's joints are numbered (leg_joint_L_1, _2, _3, _5): the guess goes by side, limb and
// order along the limb, and by where the legs and the arms meet, and finds the map a person wrote.
TEST(BoneMap, GuessFindsRiggedFiguresBonesByNameAndHierarchy) {
  const skeleton::Skeleton& s = rigged_figure().skeleton;
  auto written = read_bone_map_file(kRiggedFigureMap, s);
  ASSERT_TRUE(written) << written.error().message;
  EXPECT_EQ(written->mapped(), 19U);
  const BoneMap guessed = guess_bone_map(s);
  for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
    const auto name = [&](int j) { return j < 0 ? std::string("-") : s.names()[static_cast<std::size_t>(j)]; };
    EXPECT_EQ(name(guessed.joint[b]), name(written->joint[b])) << to_string(static_cast<HB>(b));
  }
  // And back to JSON and in again.
  auto again = bone_map_from_json_text(bone_map_to_json_text(*written, s), s);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->joint, written->joint);
}

TEST(BoneMap, BadMapsNameTheEntry) {
  const skeleton::Skeleton& s = rigged_figure().skeleton;
  const std::pair<const char*, const char*> cases[] = {
      {R"({"format": "kinema-bone-map", "version": 1, "bones": {"leftFoot": "foot_L"}})", "bones: leftFoot: no joint \"foot_L\" in the skeleton"},
      {R"({"format": "kinema-bone-map", "version": 1, "bones": {"leftFot": "leg_joint_L_3"}})", "bones.leftFot: not a bone (expected one of hips, spine"},
      {R"({"format": "kinema-bone-map", "version": 1, "bones": {"leftFoot": 3}})", "bones.leftFoot: expected a joint name, found 3"},
      {R"({"format": "kinema-bone-map", "version": 1, "bones": {"leftFoot": "leg_joint_L_3", "rightFoot": "leg_joint_L_3"}})",
       "rightFoot: joint \"leg_joint_L_3\" already plays leftFoot"},
      {R"({"format": "kinema-ik-chain", "version": 1, "bones": {}})", "format: expected \"kinema-bone-map\""},
      {R"({"format": "kinema-bone-map", "version": 1, "bonez": {}})", "bonez: not a field here"},
      {R"({"format": "kinema-bone-map", "version": 1, "bones": {)", "not valid JSON at line 1"},
  };
  for (const auto& [text, expected] : cases) {
    auto m = bone_map_from_json_text(text, s);
    ASSERT_FALSE(m) << text;
    EXPECT_NE(m.error().message.find(expected), std::string::npos) << m.error().message;
  }
  auto missing = read_bone_map_file("no-such.bone-map.json", s);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no-such.bone-map.json"), std::string::npos);
}

// A capture retargeted onto its own skeleton is itself: every mapped joint turns as the capture's
// does (world rotations), the hips travel the same path, and the hands and feet are where the
// capture's are.
TEST(Retarget, OntoItselfIsTheSameMotion) {
  const skeleton::Skeleton& s = cmu().skeleton;
  const BoneMap map = preset_bone_map(s, BoneMapPreset::Cmu);
  auto r = Retargeter::build(s, map, s, map);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FLOAT_EQ(r->scale(), 1.0F);
  skeleton::ClipSampler sampler(s, cmu().clip);
  skeleton::Pose source, target;
  float worst_turn = 0.0F, worst_end = 0.0F;
  for (double t = 0.0; t < cmu().clip.duration(); t += 1.7) {
    sampler.sample(t, source);
    r->retarget(source, target);
    const auto a = model_of(s, source), b = model_of(s, target);
    for (const int j : map.joint) {
      const glm::quat qa = skeleton::model_rotation(a, j), qb = skeleton::model_rotation(b, j);
      worst_turn = std::max(worst_turn, 1.0F - std::abs(glm::dot(qa, qb)));
    }
    EXPECT_NEAR(glm::length(at(a, map[HB::Hips]) - at(b, map[HB::Hips])), 0.0F, 1e-4F);
    for (const HB end : {HB::LeftFoot, HB::RightFoot, HB::LeftHand, HB::RightHand}) {
      worst_end = std::max(worst_end, glm::length(at(a, map[end]) - at(b, map[end])));
    }
  }
  EXPECT_LT(worst_turn, 1e-6F);
  EXPECT_LT(worst_end, 1e-4F * 26.6F);
}

// The capture's rest pose is a T-pose, RiggedFigure's an A-pose (arms 27 degrees down): at the
// capture's rest the figure's arms point where the capture's do, and its legs straight down.
TEST(Retarget, AlignsTheRestPoses) {
  const CmuOnFigure pair;
  const auto& [s, t, sm, tm] = pair;
  auto r = Retargeter::build(s, sm, t, tm);
  ASSERT_TRUE(r) << r.error().message;
  skeleton::Pose pose;
  r->retarget(s.rest_pose(), pose);
  const auto sw = model_of(s, s.rest_pose()), tw = model_of(t, pose), tw_rest = model_of(t, t.rest_pose());
  for (const auto& [from, to] : {std::pair{HB::LeftUpperArm, HB::LeftLowerArm}, std::pair{HB::LeftLowerArm, HB::LeftHand},
                                  std::pair{HB::RightUpperArm, HB::RightLowerArm}, std::pair{HB::LeftUpperLeg, HB::LeftLowerLeg},
                                  std::pair{HB::RightLowerLeg, HB::RightFoot}}) {
    const glm::vec3 ds = glm::normalize(at(sw, sm[to]) - at(sw, sm[from]));
    const glm::vec3 dt = glm::normalize(at(tw, tm[to]) - at(tw, tm[from]));
    const glm::vec3 d0 = glm::normalize(at(tw_rest, tm[to]) - at(tw_rest, tm[from]));
    EXPECT_GT(glm::dot(ds, dt), 0.99999F) << to_string(from);
    if (from == HB::LeftUpperArm) {
      EXPECT_LT(glm::dot(ds, d0), 0.95F);  // the figure's own rest arm is elsewhere
    }
  }
}

// CMU 01_01 on RiggedFigure: the hands' and feet's paths about the shoulder and hip, divided by the
// arm's or leg's length, follow the capture's within 5% of that length (the issue's check). The
// rotations alone come close (the figure's forearm is longer for its arm than the capture's); the
// limb IK makes the paths the capture's.
std::array<float, 4> worst_limb_paths(const RetargetOptions& options) {
  const CmuOnFigure pair;
  const auto& [s, t, sm, tm] = pair;
  auto r = Retargeter::build(s, sm, t, tm, options).value();
  const auto sr = model_of(s, s.rest_pose()), tr = model_of(t, t.rest_pose());
  struct Limb {
    HB root, mid, tip;
  };
  const Limb limbs[] = {{HB::LeftUpperLeg, HB::LeftLowerLeg, HB::LeftFoot}, {HB::RightUpperLeg, HB::RightLowerLeg, HB::RightFoot},
                        {HB::LeftUpperArm, HB::LeftLowerArm, HB::LeftHand}, {HB::RightUpperArm, HB::RightLowerArm, HB::RightHand}};
  const auto length = [&](const std::vector<glm::mat4>& m, const BoneMap& map, const Limb& l) {
    return glm::length(at(m, map[l.mid]) - at(m, map[l.root])) + glm::length(at(m, map[l.tip]) - at(m, map[l.mid]));
  };
  skeleton::ClipSampler sampler(s, cmu().clip);
  skeleton::Pose source, target;
  std::array<float, 4> worst{};
  for (std::size_t f = 0; f < 2752; f += 11) {
    sampler.sample(static_cast<double>(f) * cmu().frame_time, source);
    r.retarget(source, target);
    const auto a = model_of(s, source), b = model_of(t, target);
    for (std::size_t k = 0; k < 4; ++k) {
      const Limb& l = limbs[k];
      const glm::vec3 ps = (at(a, sm[l.tip]) - at(a, sm[l.root])) / length(sr, sm, l);
      const glm::vec3 pt = (at(b, tm[l.tip]) - at(b, tm[l.root])) / length(tr, tm, l);
      worst[k] = std::max(worst[k], glm::length(ps - pt));
    }
  }
  return worst;
}

TEST(Retarget, Cmu0101OnRiggedFigureFollowsTheCapturesLimbPaths) {
  RetargetOptions rotations_only;
  rotations_only.limb_ik = false;
  const auto fk = worst_limb_paths(rotations_only), ik = worst_limb_paths({});
  std::printf("limb paths, worst difference / limb length, rotations only: legs %.4f %.4f, arms %.4f %.4f; with limb IK: %.5f %.5f, %.5f %.5f\n",
              fk[0], fk[1], fk[2], fk[3], ik[0], ik[1], ik[2], ik[3]);
  for (const float w : ik) EXPECT_LT(w, 0.05F);
  for (const float w : ik) EXPECT_LT(w, 1e-3F);  // the IK meets them
  EXPECT_LT(std::max(fk[0], fk[1]), 0.05F);       // the legs' proportions are alike
}

// The limb IK corrects: it turns the limbs no further than the proportions need (no flip of a
// straight arm about its own axis, no knee bent backwards).
TEST(Retarget, LimbIkOnlyCorrectsTheRotations) {
  const CmuOnFigure pair;
  const auto& [s, t, sm, tm] = pair;
  RetargetOptions fk_only;
  fk_only.limb_ik = false;
  auto with_ik = Retargeter::build(s, sm, t, tm).value();
  auto without = Retargeter::build(s, sm, t, tm, fk_only).value();
  skeleton::ClipSampler sampler(s, cmu().clip);
  skeleton::Pose source, a, b;
  float worst = 0.0F;
  for (std::size_t f = 0; f < 2752; f += 7) {
    sampler.sample(static_cast<double>(f) * cmu().frame_time, source);
    with_ik.retarget(source, a);
    without.retarget(source, b);
    const auto ma = model_of(t, a), mb = model_of(t, b);
    for (const HB bone : {HB::LeftUpperArm, HB::LeftLowerArm, HB::RightUpperArm, HB::RightLowerArm, HB::LeftUpperLeg, HB::LeftLowerLeg,
                          HB::RightUpperLeg, HB::RightLowerLeg, HB::LeftHand, HB::RightFoot}) {
      worst = std::max(worst, skeleton::angle_between(skeleton::model_rotation(ma, tm[bone]), skeleton::model_rotation(mb, tm[bone])));
    }
  }
  std::printf("limb IK turned a bone by at most %.2f degrees\n", worst * 57.29578F);
  EXPECT_LT(worst, 0.35F);  // 20 degrees
}

TEST(Retarget, TheHipsTravelAtTheHipHeightsRatio) {
  const CmuOnFigure pair;
  const auto& [s, t, sm, tm] = pair;
  auto r = Retargeter::build(s, sm, t, tm);
  ASSERT_TRUE(r);
  // Hip heights above the ankles at rest: RiggedFigure 0.686 - 0.085, CMU 0 - (-15.56).
  EXPECT_NEAR(r->scale(), (0.686F - 0.085F) / 15.698F, 0.002F);
  skeleton::ClipSampler sampler(s, cmu().clip);
  skeleton::Pose source, target;
  for (const double time : {0.0, 5.0, 20.0}) {
    sampler.sample(time, source);
    r->retarget(source, target);
    const glm::vec3 hs = at(model_of(s, source), sm[HB::Hips]), ht = at(model_of(t, target), tm[HB::Hips]);
    EXPECT_NEAR(glm::length(ht - hs * r->scale()), 0.0F, 1e-4F) << time;
  }
  RetargetOptions in_place;
  in_place.root_motion = false;
  auto still = Retargeter::build(s, sm, t, tm, in_place);
  ASSERT_TRUE(still);
  sampler.sample(20.0, source);
  still->retarget(source, target);
  const glm::vec3 ht = at(model_of(t, target), tm[HB::Hips]);
  EXPECT_NEAR(ht.x, 0.0F, 1e-4F);
  EXPECT_NEAR(ht.z, 0.0F, 1e-3F);
}

TEST(Retarget, RetargetedClipPlaysThePosesRetargetFrameByFrameGives) {
  const skeleton::Skeleton& s = cmu().skeleton;
  const skeleton::Skeleton& t = rigged_figure().skeleton;
  auto r = Retargeter::build(s, preset_bone_map(s, BoneMapPreset::Cmu), t, read_bone_map_file(kRiggedFigureMap, t).value());
  ASSERT_TRUE(r);
  auto raw = r->retarget_clip(cmu().clip, 1.0 / 30.0);
  ASSERT_TRUE(raw) << raw.error().message;
  auto clip = anim::Clip::build(*raw);
  ASSERT_TRUE(clip) << clip.error().message;
  skeleton::ClipSampler target_sampler(t, *clip), source_sampler(s, cmu().clip);
  skeleton::Pose played, source, direct;
  for (const int f : {0, 33, 400}) {
    const double time = f / 30.0;
    target_sampler.sample(time, played);
    source_sampler.sample(time, source);
    r->retarget(source, direct);
    const auto a = model_of(t, played), b = model_of(t, direct);
    for (std::size_t j = 0; j < t.joint_count(); ++j) EXPECT_NEAR(glm::length(at(a, static_cast<int>(j)) - at(b, static_cast<int>(j))), 0.0F, 1e-5F);
  }
}

}  // namespace retarget_tests
