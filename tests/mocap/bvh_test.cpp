// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/bvh.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kinema/core/file.h"
#include "kinema/core/random.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/pose.h"

using namespace kinema;
using namespace kinema::mocap;

namespace {

const std::string kData = KINEMA_SHARED_DATA_DIR "/bvh/";

const nlohmann::json& reference() {
  static const nlohmann::json r = nlohmann::json::parse(read_whole_file(kData + "reference.json").value());
  return r;
}

// World matrices of the capture's clip sampled at time t.
std::vector<glm::mat4> world_at(const MotionCapture& m, double t) {
  skeleton::ClipSampler sampler(m.skeleton, m.clip);
  skeleton::Pose pose;
  sampler.sample(t, pose);
  std::vector<glm::mat4> model(m.skeleton.joint_count());
  skeleton::local_to_model(m.skeleton, pose, model);
  return model;
}

float figure_height(const MotionCapture& m) {
  std::vector<glm::mat4> model(m.skeleton.joint_count());
  skeleton::local_to_model(m.skeleton, m.skeleton.rest_pose(), model);
  float lo = 1e30F, hi = -1e30F;
  for (const glm::mat4& x : model) {
    lo = std::min(lo, x[3].y);
    hi = std::max(hi, x[3].y);
  }
  return hi - lo;
}

// The reference's joint key: a name, or "ENDSITE(first under LeftHand, parent LFingers)".
int joint_of(const MotionCapture& m, const std::string& key) {
  const auto parent = key.find("parent ");
  if (key.rfind("ENDSITE", 0) == 0 && parent != std::string::npos) {
    return m.skeleton.find(key.substr(parent + 7, key.size() - parent - 8) + "_End");
  }
  return m.skeleton.find(key);
}

struct Cmu {
  Bvh bvh;
  MotionCapture capture;
};
const Cmu& cmu() {
  static const Cmu c = [] {
    Bvh bvh = read_bvh(kData + "cmu_01_01.bvh").value();
    MotionCapture m = to_motion_capture(bvh).value();
    return Cmu{std::move(bvh), std::move(m)};
  }();
  return c;
}

void check_against_three(const std::string& file, RootOffset convention, const char* samples_key) {
  const nlohmann::json& ref = reference()["files"][file];
  auto bvh = read_bvh(kData + file);
  ASSERT_TRUE(bvh) << bvh.error().message;
  EXPECT_EQ(bvh->frame_count, ref["frame_count"].get<std::size_t>());
  EXPECT_DOUBLE_EQ(bvh->frame_time, ref["frame_time_header"].get<double>());
  EXPECT_EQ(bvh->channel_count, ref["total_channels"].get<std::size_t>());
  std::size_t joints = 0, end_sites = 0;
  for (const BvhJoint& j : bvh->joints) (j.end_site ? end_sites : joints) += 1;
  EXPECT_EQ(joints, ref["joint_count"].get<std::size_t>());
  EXPECT_EQ(end_sites, ref["end_site_count"].get<std::size_t>());
  std::size_t named = 0;
  for (const BvhJoint& j : bvh->joints) {
    if (j.end_site) continue;
    ASSERT_LT(named, ref["joint_names"].size());
    EXPECT_EQ(j.name, ref["joint_names"][named++].get<std::string>());
  }
  BvhImportOptions options;
  options.root_offset = convention;
  auto m = to_motion_capture(*bvh, options);
  ASSERT_TRUE(m) << m.error().message;
  const float tolerance = 1e-4F * figure_height(*m);
  int checked = 0;
  for (const auto& [frame_key, sample] : ref[samples_key].items()) {
    const std::size_t frame = std::stoul(frame_key.substr(6));
    const std::vector<glm::mat4> world = world_at(*m, static_cast<double>(frame) * bvh->frame_time);
    for (const auto& [name, expected] : sample["joints"].items()) {
      const int j = joint_of(*m, name);
      ASSERT_GE(j, 0) << name;
      const glm::mat4& x = world[static_cast<std::size_t>(j)];
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(x[3][c], expected["world_position"][c].get<float>(), tolerance) << file << " frame " << frame << " " << name;
      }
      if (expected.contains("world_quaternion_xyzw")) {
        const glm::quat q = glm::normalize(glm::quat_cast(glm::mat3(x)));
        const auto& e = expected["world_quaternion_xyzw"];
        const glm::quat want(e[3].get<float>(), e[0].get<float>(), e[1].get<float>(), e[2].get<float>());
        EXPECT_NEAR(std::abs(glm::dot(q, want)), 1.0F, 1e-5F) << file << " frame " << frame << " " << name;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 21);  // 3 frames x 7 joints
}

TEST(Bvh, Cmu0101MatchesThreeJsBvhLoader) { check_against_three("cmu_01_01.bvh", RootOffset::AddedToChannels, "samples"); }

TEST(Bvh, PymoWalkMatchesThreeJsBvhLoaderWithTheRootOffsetAdded) {
  check_against_three("pymo_AV_8Walk_Meredith_HVHA_Rep1.bvh", RootOffset::AddedToChannels, "samples");
}

TEST(Bvh, PymoWalkWithAbsoluteRootPositionsMatchesTheOtherConvention) {
  check_against_three("pymo_AV_8Walk_Meredith_HVHA_Rep1.bvh", RootOffset::Ignored, "samples_root_position_absolute");
}

TEST(Bvh, FramePoseIsTheClipAtTheFrame) {
  const Bvh* bvh = &cmu().bvh;
  const MotionCapture* m = &cmu().capture;
  skeleton::Pose from_frame, from_clip;
  skeleton::ClipSampler sampler(m->skeleton, m->clip);
  for (const std::size_t f : {0UL, 1UL, 777UL, 2751UL}) {
    frame_pose(*bvh, f, {}, m->skeleton, from_frame);
    sampler.sample(static_cast<double>(f) * bvh->frame_time, from_clip);
    for (std::size_t j = 0; j < m->skeleton.joint_count(); ++j) {
      EXPECT_NEAR(glm::length(from_frame.translation[j] - from_clip.translation[j]), 0.0F, 1e-5F);
      EXPECT_NEAR(std::abs(glm::dot(from_frame.rotation[j], from_clip.rotation[j])), 1.0F, 1e-6F);
    }
  }
}

std::string small_bvh(const std::string& motion_lines, const std::string& frames = "2") {
  return "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 1 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
         "\tJOINT Knee\n\t{\n\t\tOFFSET 0 -0.5 0\n\t\tCHANNELS 1 Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -0.5 0\n\t\t}\n\t}\n}\n"
         "MOTION\nFrames: " +
         frames + "\nFrame Time: .5\n" + motion_lines;
}

TEST(Bvh, ReadsCrlfTabsAndAnyChannelOrder) {
  const std::string lf = small_bvh("0 0 0 0 0 0 90\n1 2 3 10 20 30 -45\n");
  std::string crlf;
  for (const char c : lf) {
    if (c == '\n') crlf += "\r\n";
    else crlf += c;
  }
  auto a = parse_bvh(lf, "lf.bvh");
  auto b = parse_bvh("  " + crlf + "\r\n\r\n", "crlf.bvh");
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(a->motion, b->motion);
  EXPECT_DOUBLE_EQ(a->frame_time, 0.5);
  ASSERT_EQ(a->joints.size(), 3U);
  EXPECT_EQ(a->joints[2].name, "Knee_End");
  // Frame 0: the knee turned 90 degrees about x carries the end site from (0, -0.5, 0) below the
  // knee to (0, 0, -0.5) in front of it: R_x(90) (0, -0.5, 0) = (0, 0, -0.5).
  auto m = to_motion_capture(*a);
  ASSERT_TRUE(m) << m.error().message;
  const std::vector<glm::mat4> world = world_at(*m, 0.0);
  EXPECT_NEAR(world[2][3].x, 0.0F, 1e-6F);
  EXPECT_NEAR(world[2][3].y, 0.5F, 1e-6F);
  EXPECT_NEAR(world[2][3].z, -0.5F, 1e-6F);
  // Frame 1: Z, then X, then Y, each about the axes the previous ones turned (intrinsic):
  // R = Rz(10) Rx(20) Ry(30), and the root at OFFSET + (1, 2, 3).
  const std::vector<glm::mat4> world1 = world_at(*m, 0.5);
  const glm::quat r = glm::angleAxis(glm::radians(10.0F), glm::vec3(0, 0, 1)) * glm::angleAxis(glm::radians(20.0F), glm::vec3(1, 0, 0)) *
                      glm::angleAxis(glm::radians(30.0F), glm::vec3(0, 1, 0));
  const glm::vec3 knee = glm::vec3(1, 3, 3) + r * glm::vec3(0, -0.5F, 0);
  EXPECT_NEAR(glm::length(glm::vec3(world1[1][3]) - knee), 0.0F, 1e-6F);
}

struct BadCase {
  const char* what;
  std::string text;
  const char* expected;  // a fragment of the message, with line and column
};

// `text` with `length` characters replaced by `with`, `skip` characters after the first `find`.
std::string edited(std::string text, const char* find, std::size_t skip, std::size_t length, const char* with) {
  text.replace(text.find(find) + skip, length, with);
  return text;
}

TEST(Bvh, BadInputNamesTheLineAndColumn) {
  const std::string good = small_bvh("0 0 0 0 0 0 90\n1 2 3 10 20 30 -45\n");
  const BadCase cases[] = {
      {"too few numbers", small_bvh("0 0 0 0 0 0\n1 2 3 10 20 30 -45\n"), "t.bvh:19:12: frame 0 has 6 numbers; its channels need 7"},
      {"too many numbers", small_bvh("0 0 0 0 0 0 90 7\n1 2 3 10 20 30 -45\n"), "t.bvh:19:16: frame 0 has more than the 7 numbers"},
      {"a word among the numbers", small_bvh("0 0 0 0 0 zero 90\n1 2 3 10 20 30 -45\n"), "t.bvh:19:11: frame 0: expected a number, found \"zero\""},
      {"not finite", small_bvh("0 0 0 0 0 0 nan\n1 2 3 10 20 30 -45\n"), "t.bvh:19:13: frame 0: \"nan\" is not a finite number"},
      {"fewer frames than announced", small_bvh("0 0 0 0 0 0 90\n"), "the file ends after 1 of the 2 frames"},
      {"more frames than announced", small_bvh("0 0 0 0 0 0 90\n1 2 3 10 20 30 -45\n4 4 4 4 4 4 4\n"), "t.bvh:21:1: more frames than the 2"},
      {"zero frames", small_bvh("", "0"), "t.bvh:17:1: Frames: expected a whole number of frames of at least 1"},
      {"an absurd frame count", small_bvh("0 0 0 0 0 0 90\n", "2000000000"), "frames of 7 numbers cannot fit"},
      {"a negative frame time", edited(good, "Time: .5", 6, 2, "-1"),
       "Frame Time: must be above 0 seconds"},
      {"an unknown channel", edited(good, "Xrotation\n", 0, 9, "Wrotation"),
       "t.bvh:9:14: CHANNELS: \"Wrotation\" is not a channel"},
      {"a missing brace", edited(good, "\t}\n}\n", 0, 3, ""),
       "\"MOTION\" inside joint \"Hips\" (a missing \"}\")"},
      {"a non-number offset", edited(good, "-0.5", 0, 4, "down"),
       "t.bvh:8:12: OFFSET: expected a number, found \"down\""},
      {"a duplicate name", edited(good, "Knee", 0, 4, "Hips"),
       "t.bvh:6:8: joint name \"Hips\" is used twice (first on line 2)"},
      {"not BVH", "{\"json\": true}", "t.bvh:1:1: expected HIERARCHY"},
      {"empty", "", "t.bvh:1:1: expected HIERARCHY"},
  };
  ASSERT_TRUE(parse_bvh(good, "t.bvh"));
  for (const BadCase& c : cases) {
    auto r = parse_bvh(c.text, "t.bvh");
    ASSERT_FALSE(r) << c.what;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << c.what << ": " << r.error().message;
  }
}

// Read, write, read: the same motion to the printed precision, in every rotation order.
TEST(Bvh, WriteThenReadGivesTheSameMotion) {
  const Bvh* bvh = &cmu().bvh;
  const MotionCapture* m = &cmu().capture;
  const float height = figure_height(*m);
  for (const anim::EulerOrder order : {anim::EulerOrder::ZYX, anim::EulerOrder::XYZ, anim::EulerOrder::YXZ, anim::EulerOrder::ZXY,
                                       anim::EulerOrder::YZX, anim::EulerOrder::XZY}) {
    BvhWriteOptions w;
    w.order = order;
    w.frame_time = bvh->frame_time;
    auto text = write_bvh(m->skeleton, m->clip, w);
    ASSERT_TRUE(text) << text.error().message;
    EXPECT_TRUE(text->warnings.empty());
    auto again = parse_bvh(text->text, "again.bvh");
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_EQ(again->frame_count, bvh->frame_count);
    auto m2 = to_motion_capture(*again);
    ASSERT_TRUE(m2) << m2.error().message;
    ASSERT_EQ(m2->skeleton.joint_count(), m->skeleton.joint_count());
    float worst = 0.0F;
    for (std::size_t f = 0; f < bvh->frame_count; f += 97) {
      const double t = static_cast<double>(f) * bvh->frame_time;
      const std::vector<glm::mat4> a = world_at(*m, t), b = world_at(*m2, t);
      for (std::size_t j = 0; j < a.size(); ++j) worst = std::max(worst, glm::length(glm::vec3(a[j][3]) - glm::vec3(b[j][3])));
    }
    // Six decimals of degrees (2e-8 rad) over a chain of a few joints: far below 1e-5 of the height.
    EXPECT_LT(worst, 1e-5F * height) << anim::to_string(order);
  }
}

// A glTF character's animation written as BVH moves its joints where the glTF does (BVH bakes the
// rest rotations into each frame and has no scale: CesiumMan has none to lose).
TEST(Bvh, GltfCharacterWrittenAsBvhMovesItsJointsTheSame) {
  auto character = skeleton::read_gltf_character(KINEMA_SHARED_DATA_DIR "/gltf/CesiumMan/CesiumMan.gltf");
  ASSERT_TRUE(character) << character.error().message;
  ASSERT_FALSE(character->clips.empty());
  const skeleton::Skeleton& s = character->skeleton;
  BvhWriteOptions w;
  w.frame_time = 1.0 / 30.0;
  auto text = write_bvh(s, character->clips[0], w);
  ASSERT_TRUE(text) << text.error().message;
  auto bvh = parse_bvh(text->text, "CesiumMan.bvh");
  ASSERT_TRUE(bvh) << bvh.error().message;
  auto m = to_motion_capture(*bvh);
  ASSERT_TRUE(m) << m.error().message;
  skeleton::ClipSampler sampler(s, character->clips[0]);
  skeleton::Pose pose;
  std::vector<glm::mat4> model(s.joint_count());
  float worst = 0.0F;
  int compared = 0;
  for (const std::size_t f : {0UL, 7UL, 20UL, bvh->frame_count - 1}) {
    const double t = static_cast<double>(f) * w.frame_time;
    sampler.sample(std::min(t, character->clips[0].duration()), pose);
    skeleton::local_to_model(s, pose, model);
    const std::vector<glm::mat4> written = world_at(*m, t);
    for (std::size_t j = 0; j < s.joint_count(); ++j) {
      const int k = m->skeleton.find(s.names()[j]);
      if (k < 0) continue;
      worst = std::max(worst, glm::length(glm::vec3(model[j][3]) - glm::vec3(written[static_cast<std::size_t>(k)][3])));
      ++compared;
    }
  }
  EXPECT_GT(compared, 4 * 15);
  EXPECT_LT(worst, 1e-5F);  // metres, on a figure 1.5 m tall
}

TEST(Bvh, WrittenEulerAnglesAreContinuous) {
  const Bvh* bvh = &cmu().bvh;
  const MotionCapture* m = &cmu().capture;
  BvhWriteOptions w;
  w.frame_time = bvh->frame_time;
  w.order = anim::EulerOrder::XYZ;  // not the capture's order: the angles are recomputed, not copied
  auto text = write_bvh(m->skeleton, m->clip, w);
  ASSERT_TRUE(text);
  auto again = parse_bvh(text->text, "again.bvh");
  ASSERT_TRUE(again);
  double worst = 0.0;
  // (From frame 2: CMU's frame 0 holds zeros on the hands, and the capture itself jumps 154 degrees
  // into frame 1.)
  for (std::size_t f = 2; f < again->frame_count; ++f) {
    for (std::size_t c = 0; c < again->channel_count; ++c) {
      const double jump = std::abs(again->motion[f * again->channel_count + c] - again->motion[(f - 1) * again->channel_count + c]);
      worst = std::max(worst, jump);
    }
  }
  // The capture's own channels move up to 44 degrees from one frame to the next (frame 2017); a
  // wrapped angle would jump about 360 degrees and the other angle triple about 180.
  EXPECT_LT(worst, 90.0);
}

}  // namespace
