// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/walk.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kinema/mocap/bone_map.h"
#include "kinema/mocap/cleanup.h"
#include "kinema/mocap/retarget_motion.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/pose.h"

using namespace kinema;
using namespace kinema::mocap;

namespace walk_tests {  // (named: the unity build puts this file beside the other mocap tests)

// Every joint's model position at each frame of the capture.
std::vector<std::vector<glm::mat4>> frames_of(const MotionCapture& m) {
  std::vector<std::vector<glm::mat4>> out(m.frame_count, std::vector<glm::mat4>(m.skeleton.joint_count()));
  skeleton::ClipSampler sampler(m.skeleton, m.clip);
  skeleton::Pose pose;
  for (std::size_t f = 0; f < m.frame_count; ++f) {
    sampler.sample(static_cast<double>(f) * m.frame_time, pose);
    skeleton::local_to_model(m.skeleton, pose, out[f]);
  }
  return out;
}

// The walk does what it says: a planted ankle stays where it landed (to float precision), each foot
// lands one stride (speed x cycle) beyond its last landing, and the hips travel at the speed.
TEST(Walk, PlantedFeetStayStillAndLandOneStrideApart) {
  const WalkSettings s;
  const MotionCapture walk = procedural_walk(s).value();
  EXPECT_EQ(walk.frame_count, 241U);
  EXPECT_NEAR(walk.clip.duration(), 4.0, 1e-9);
  const auto frames = frames_of(walk);
  const int ankles[2] = {walk.skeleton.find("LeftFoot"), walk.skeleton.find("RightFoot")};
  for (int foot = 0; foot < 2; ++foot) {
    glm::vec3 landed(0.0F);
    std::vector<float> landings;
    float drift = 0.0F;
    std::vector<char> planted(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) planted[f] = walk_foot_planted(s, foot, static_cast<double>(f) * walk.frame_time) ? 1 : 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const glm::vec3 a = skeleton::model_position(frames[f], ankles[foot]);
      if (planted[f] == 0) continue;
      if (f == 0 || planted[f - 1] == 0) {
        landed = a;
        if (f > 0) landings.push_back(a.z);
      }
      drift = std::max(drift, glm::length(a - landed));
      EXPECT_NEAR(a.y, 0.08F, 1e-4F) << "foot " << foot << " frame " << f;
    }
    EXPECT_LT(drift, 1e-4F) << "foot " << foot;
    ASSERT_GE(landings.size(), 3U) << "foot " << foot;
    for (std::size_t k = 1; k < landings.size(); ++k) EXPECT_NEAR(landings[k] - landings[k - 1], 1.0F, 1e-3F);
  }
  const int hips = walk.skeleton.find("Hips");
  const float travel = skeleton::model_position(frames.back(), hips).z - skeleton::model_position(frames.front(), hips).z;
  EXPECT_NEAR(travel, 4.0F, 1e-4F);
}

// Kinema's contact finder, which knows nothing of how the walk was made, finds its contacts, and
// measures under a centimetre of skate on it (a few frames of the cycloid's slow start and end, low
// and slow enough to pass for contact, and nothing in the stance itself).
TEST(Walk, ContactFinderFindsTheWalksContacts) {
  const WalkSettings s;
  const MotionCapture walk = procedural_walk(s).value();
  const BoneMap map = guess_bone_map(walk.skeleton);
  EXPECT_EQ(map.mapped(), kHumanBoneCount);
  const BoneMap cmu = preset_bone_map(walk.skeleton, BoneMapPreset::Cmu);
  EXPECT_EQ(map.joint, cmu.joint);
  const PoseSequence poses = sample_poses(walk.skeleton, walk.clip, walk.frame_time).value();
  const FootContacts contacts = find_foot_contacts(walk.skeleton, map, poses).value();
  for (int foot = 0; foot < 2; ++foot) {
    int agree = 0;
    for (std::size_t f = 0; f < poses.frames.size(); ++f) {
      agree += (contacts.on[static_cast<std::size_t>(foot)][f] != 0) == walk_foot_planted(s, foot, static_cast<double>(f) * poses.frame_time) ? 1 : 0;
    }
    EXPECT_GT(agree, static_cast<int>(0.9 * static_cast<double>(poses.frames.size()))) << "foot " << foot;
  }
  EXPECT_LT(foot_skate(walk.skeleton, map, poses, contacts), 0.01F);
}

// The shipped example is exactly what `kinema walk` writes, and reading it back gives the walk.
TEST(Walk, TheShippedExampleIsTheGeneratorsOutputAndReadsBackTheSame) {
  const MotionCapture walk = procedural_walk().value();
  BvhWriteOptions options;
  options.frame_time = walk.frame_time;
  const BvhText text = write_bvh(walk.skeleton, walk.clip, options).value();
  EXPECT_TRUE(text.warnings.empty());
  std::ifstream in(KINEMA_SOURCE_DIR "/scenes/mocap/walk.bvh", std::ios::binary);
  std::stringstream shipped;
  shipped << in.rdbuf();
  // The same numbers to the printed precision (the command-line test compares the text itself,
  // natively; wasm's sin and cos may differ in the last digit).
  const Bvh ours = parse_bvh(text.text, "written").value();
  const Bvh theirs = parse_bvh(shipped.str(), "scenes/mocap/walk.bvh").value();
  ASSERT_EQ(ours.motion.size(), theirs.motion.size());
  double drift = 0.0;
  for (std::size_t i = 0; i < ours.motion.size(); ++i) drift = std::max(drift, std::abs(ours.motion[i] - theirs.motion[i]));
  EXPECT_LT(drift, 1e-4) << "scenes/mocap/walk.bvh is stale: run kinema walk scenes/mocap/walk.bvh";
  const MotionCapture back = to_motion_capture(parse_bvh(text.text, "walk.bvh").value()).value();
  ASSERT_EQ(back.frame_count, walk.frame_count);
  const auto a = frames_of(walk), b = frames_of(back);
  float worst = 0.0F;
  for (std::size_t f = 0; f < a.size(); ++f) {
    for (std::size_t j = 0; j < a[f].size(); ++j) {
      const int k = back.skeleton.find(walk.skeleton.names()[j]);
      ASSERT_GE(k, 0) << walk.skeleton.names()[j];
      worst = std::max(worst, glm::length(skeleton::model_position(a[f], static_cast<int>(j)) - skeleton::model_position(b[f], k)));
    }
  }
  EXPECT_LT(worst, 1e-4F);
}

TEST(Walk, BadSettingsNameTheSetting) {
  const auto message = [](WalkSettings s) {
    auto r = procedural_walk(s);
    return r ? std::string() : r.error().message;
  };
  WalkSettings s;
  s.duty = 0.5;
  EXPECT_NE(message(s).find("duty"), std::string::npos);
  s = {};
  s.fps = std::nan("");
  EXPECT_NE(message(s).find("fps"), std::string::npos);
  s = {};
  s.seconds = 1e9;
  EXPECT_NE(message(s).find("seconds"), std::string::npos);
  s = {};
  s.speed = 2.5;  // a 2.5 m stride
  EXPECT_NE(message(s).find("must be below"), std::string::npos) << message(s);
}

// retarget_motion is the retargeter frame by frame (what retarget_clip keys, sampled), then the
// clean-up: onto RiggedFigure the walk gains skate (the figure's legs are not the walker's), and
// fix_feet takes it away.
TEST(RetargetMotion, IsTheRetargetedClipThenTheCleanUp) {
  const MotionCapture walk = procedural_walk().value();
  const skeleton::Character figure = skeleton::read_gltf_character(KINEMA_SHARED_DATA_DIR "/gltf/RiggedFigure/RiggedFigure.gltf").value();
  const BoneMap map = read_bone_map_file(KINEMA_SOURCE_DIR "/scenes/mocap/riggedfigure.bone-map.json", figure.skeleton).value();
  const Retargeter r = Retargeter::build(walk.skeleton, guess_bone_map(walk.skeleton), figure.skeleton, map).value();
  const double dt = 1.0 / 30.0;
  const RetargetedMotion plain = retarget_motion(r, walk.clip, map, dt).value();
  const PoseSequence keyed = sample_poses(figure.skeleton, anim::Clip::build(r.retarget_clip(walk.clip, dt).value()).value(), dt).value();
  ASSERT_EQ(plain.poses.frames.size(), keyed.frames.size());
  float worst = 0.0F;
  for (std::size_t f = 0; f < keyed.frames.size(); ++f) {
    for (std::size_t j = 0; j < figure.skeleton.joint_count(); ++j) {
      worst = std::max(worst, glm::length(plain.poses.frames[f].translation[j] - keyed.frames[f].translation[j]));
      worst = std::max(worst, 1.0F - std::abs(glm::dot(plain.poses.frames[f].rotation[j], keyed.frames[f].rotation[j])));
    }
  }
  EXPECT_LT(worst, 1e-6F);
  EXPECT_EQ(plain.skate_after, plain.skate_before);
  ASSERT_EQ(plain.contacts.on.size(), 2U);
  MotionCleanup cleanup;
  cleanup.fix_feet = true;
  cleanup.filter = 6.0;
  const RetargetedMotion fixed = retarget_motion(r, walk.clip, map, dt, cleanup).value();
  std::printf("walk on RiggedFigure: foot skate %.3f before, %.5f after (figure units)\n", fixed.skate_before, fixed.skate_after);
  EXPECT_GT(fixed.skate_before, 0.005F);  // RiggedFigure's legs are not the walker's
  EXPECT_LT(fixed.skate_after, 1e-4F);
  cleanup.filter = 20.0;  // at or above half of 30 frames a second
  auto bad = retarget_motion(r, walk.clip, map, dt, cleanup);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("filter"), std::string::npos);
}

}  // namespace walk_tests
