// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/cleanup.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "kinema/mocap/bvh.h"
#include "kinema/mocap/retarget.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/pose.h"

using namespace kinema;
using namespace kinema::mocap;

namespace cleanup_tests {  // (named: the unity build puts this file beside the other mocap tests)

constexpr double kPi = 3.14159265358979323846;

// One joint, its translation x and its rotation about y given per frame.
struct Signal {
  skeleton::Skeleton skeleton;
  PoseSequence poses;
};

Signal signal(double rate, double seconds, double (*x)(double), double (*angle)(double)) {
  Signal s;
  skeleton::RawSkeleton raw;
  raw.joints.resize(1);
  raw.joints[0].name = "root";
  s.skeleton = skeleton::Skeleton::build(raw).value();
  s.poses.frame_time = 1.0 / rate;
  const auto n = static_cast<std::size_t>(seconds * rate);
  for (std::size_t f = 0; f < n; ++f) {
    const double t = static_cast<double>(f) / rate;
    skeleton::Pose p = s.skeleton.rest_pose();
    p.translation[0].x = static_cast<float>(x(t));
    p.rotation[0] = glm::angleAxis(static_cast<float>(angle(t)), glm::vec3(0, 1, 0));
    s.poses.frames.push_back(p);
  }
  return s;
}

// The zero-phase low-pass passes a sine at the Butterworth filter's squared gain (the published
// formula 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^4), one pass's gain squared) and moves no peak.
TEST(Cleanup, FilterGainIsTheButterworthFormulaAndHasNoLag) {
  for (const double f : {1.0, 4.0, 6.0, 12.0}) {
    static double freq;
    freq = f;
    Signal s = signal(120.0, 6.0, [](double t) { return std::sin(2.0 * kPi * freq * t); }, [](double t) { return 0.0 * t; });
    ASSERT_TRUE(filter_poses(s.skeleton, s.poses, 6.0));
    // Amplitude and peak position over the middle (away from the ends).
    double peak = 0.0;
    std::size_t at = 0;
    for (std::size_t k = 240; k < 480; ++k) {
      const double v = s.poses.frames[k].translation[0].x;
      if (v > peak) {
        peak = v;
        at = k;
      }
    }
    EXPECT_NEAR(peak, low_pass_gain(f, 6.0, 120.0), 0.01) << f << " Hz";
    if (peak > 0.1) {
      // The input's peaks lie at t = (1/4 + k) / f; the filtered one on the nearest frame to one.
      const double t = static_cast<double>(at) / 120.0;
      const double cycles = t * f - 0.25;
      EXPECT_NEAR(cycles, std::round(cycles), 0.5 * f / 120.0 + 1e-9) << f << " Hz";
    }
  }
  EXPECT_NEAR(low_pass_gain(6.0, 6.0, 120.0), 0.5, 1e-12);
}

// Rotations filter on their logarithms: a turn about y with a 30 Hz tremor comes out as the turn,
// and a joint spinning past whole turns is not wrapped back.
TEST(Cleanup, FilterSmoothsRotationsAndUnwrapsWholeTurns) {
  Signal s = signal(120.0, 4.0, [](double t) { return 0.0 * t; }, [](double t) { return 0.6 * std::sin(2.0 * kPi * 0.5 * t) + 0.05 * std::sin(2.0 * kPi * 30.0 * t); });
  ASSERT_TRUE(filter_poses(s.skeleton, s.poses, 6.0));
  double worst = 0.0;
  for (std::size_t k = 24; k + 24 < s.poses.frames.size(); ++k) {
    const double t = static_cast<double>(k) / 120.0;
    const glm::quat want = glm::angleAxis(static_cast<float>(0.6 * std::sin(2.0 * kPi * 0.5 * t)), glm::vec3(0, 1, 0));
    worst = std::max(worst, static_cast<double>(skeleton::angle_between(want, s.poses.frames[k].rotation[0])));
  }
  EXPECT_LT(worst, 0.002);  // the tremor (0.05 rad) gone, the turn kept to 0.1 degrees
  Signal spin = signal(120.0, 4.0, [](double t) { return 0.0 * t; }, [](double t) { return 1.5 * kPi * t; });  // three whole turns
  Signal original = spin;
  ASSERT_TRUE(filter_poses(spin.skeleton, spin.poses, 6.0));
  double drift = 0.0;
  for (std::size_t k = 0; k < spin.poses.frames.size(); ++k) {
    drift = std::max(drift, static_cast<double>(skeleton::angle_between(original.poses.frames[k].rotation[0], spin.poses.frames[k].rotation[0])));
  }
  EXPECT_LT(drift, 1e-3);  // a steady spin passes a low-pass as it is
}

TEST(Cleanup, BadCutoffsAreRefused) {
  Signal s = signal(30.0, 1.0, [](double t) { return t; }, [](double t) { return t; });
  auto r = filter_poses(s.skeleton, s.poses, 20.0);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("below half the frame rate (15"), std::string::npos) << r.error().message;
  EXPECT_FALSE(filter_poses(s.skeleton, s.poses, 0.0));
}

// CMU 01_01 on RiggedFigure: the feet's contacts are found (a walk: each foot down about 60% of the
// time), and while they last a planted foot moves less than 1 cm once foot skate is removed.
TEST(Cleanup, PlantedFeetMoveLessThanACentimetreAfterFootSkateRemoval) {
  const std::string data = KINEMA_SHARED_DATA_DIR;
  const MotionCapture capture = to_motion_capture(read_bvh(data + "/bvh/cmu_01_01.bvh").value()).value();
  const skeleton::Character figure = skeleton::read_gltf_character(data + "/gltf/RiggedFigure/RiggedFigure.gltf").value();
  const BoneMap map = read_bone_map_file(KINEMA_SOURCE_DIR "/scenes/mocap/riggedfigure.bone-map.json", figure.skeleton).value();
  const Retargeter r = Retargeter::build(capture.skeleton, preset_bone_map(capture.skeleton, BoneMapPreset::Cmu), figure.skeleton, map).value();
  const anim::Clip clip = anim::Clip::build(r.retarget_clip(capture.clip, 1.0 / 30.0).value()).value();
  PoseSequence poses = sample_poses(figure.skeleton, clip, 1.0 / 30.0).value();
  EXPECT_EQ(poses.frames.size(), 688U);
  const FootContacts contacts = find_foot_contacts(figure.skeleton, map, poses).value();
  double down[2] = {};
  int changes[2] = {};
  for (std::size_t k = 0; k < 2; ++k) {
    for (std::size_t f = 0; f < poses.frames.size(); ++f) {
      down[k] += contacts.on[k][f];
      if (f > 0 && contacts.on[k][f] != contacts.on[k][f - 1]) ++changes[k];
    }
    down[k] /= static_cast<double>(poses.frames.size());
  }
  const float before = foot_skate(figure.skeleton, map, poses, contacts);
  ASSERT_TRUE(remove_foot_skate(figure.skeleton, map, poses, contacts));
  const float after = foot_skate(figure.skeleton, map, poses, contacts);
  std::printf("feet down %.0f%% and %.0f%% of the frames (%d and %d changes), foot skate %.2f cm before, %.3f cm after\n", 100.0 * down[0],
              100.0 * down[1], changes[0], changes[1], 100.0F * before, 100.0F * after);
  for (const double d : down) {
    EXPECT_GT(d, 0.3);
    EXPECT_LT(d, 0.9);
  }
  for (const int c : changes) EXPECT_GE(c, 20);  // CMU 01_01 walks about a dozen steps per foot
  EXPECT_LT(after, 0.01F);
  EXPECT_LT(after, before);
  // The sequence is a clip again.
  auto raw = to_raw_clip(figure.skeleton, poses);
  auto cleaned = anim::Clip::build(raw);
  ASSERT_TRUE(cleaned) << cleaned.error().message;
  EXPECT_NEAR(cleaned->duration(), 687.0 / 30.0, 1e-9);
}

// A walk played in place and back: in place the hips stay over their first spot (height free),
// and putting the travel back gives the walk again.
TEST(Cleanup, RootMotionComesOutAndGoesBackIn) {
  const MotionCapture capture = to_motion_capture(read_bvh(KINEMA_SHARED_DATA_DIR "/bvh/cmu_01_01.bvh").value()).value();
  const BoneMap map = preset_bone_map(capture.skeleton, BoneMapPreset::Cmu);
  const PoseSequence walk = sample_poses(capture.skeleton, capture.clip, 1.0 / 30.0).value();
  for (const bool turn : {false, true}) {
    PoseSequence poses = walk;
    const RootMotion motion = extract_root_motion(capture.skeleton, map, poses, turn).value();
    std::vector<glm::mat4> m(capture.skeleton.joint_count()), original(capture.skeleton.joint_count());
    skeleton::local_to_model(capture.skeleton, walk.frames[0], original);
    const glm::vec3 start(original[0][3]);
    float travelled = 0.0F;
    for (std::size_t f = 0; f < poses.frames.size(); ++f) {
      skeleton::local_to_model(capture.skeleton, poses.frames[f], m);
      EXPECT_NEAR(m[0][3].x, start.x, 1e-3F);
      EXPECT_NEAR(m[0][3].z, start.z, 1e-3F);
      travelled = std::max(travelled, glm::length(motion.offset[f]));
    }
    EXPECT_GT(travelled, 20.0F);  // CMU 01_01 walks about 40 of its units (2.3 m)
    ASSERT_TRUE(apply_root_motion(capture.skeleton, map, poses, motion));
    float worst = 0.0F;
    for (std::size_t f = 0; f < poses.frames.size(); f += 7) {
      skeleton::local_to_model(capture.skeleton, poses.frames[f], m);
      skeleton::local_to_model(capture.skeleton, walk.frames[f], original);
      for (std::size_t j = 0; j < m.size(); ++j) worst = std::max(worst, glm::length(glm::vec3(m[j][3]) - glm::vec3(original[j][3])));
    }
    EXPECT_LT(worst, 1e-3F) << (turn ? "with the turn" : "travel only");
  }
}

// CMU 01_01's walk has a loop: a pair of frames a step cycle or more apart whose poses (about the
// hips) are nearly the same; looped in place with its seam blended, the wrap is no bigger a step
// than the loop's own frame-to-frame steps.
TEST(Cleanup, FindsALoopInTheWalkAndBlendsItsSeam) {
  const MotionCapture capture = to_motion_capture(read_bvh(KINEMA_SHARED_DATA_DIR "/bvh/cmu_01_01.bvh").value()).value();
  const BoneMap map = preset_bone_map(capture.skeleton, BoneMapPreset::Cmu);
  const PoseSequence walk = sample_poses(capture.skeleton, capture.clip, 1.0 / 30.0).value();
  LoopOptions options;
  options.min_seconds = 0.8;
  const Loop loop = find_loop(capture.skeleton, map, walk, options).value();
  const LoopedSequence looped = make_loop(capture.skeleton, map, walk, loop).value();
  // The loop's frame-to-frame steps and its wrap (last frame to first), about the hips.
  std::vector<std::vector<glm::mat4>> m(looped.poses.frames.size(), std::vector<glm::mat4>(capture.skeleton.joint_count()));
  for (std::size_t f = 0; f < m.size(); ++f) skeleton::local_to_model(capture.skeleton, looped.poses.frames[f], m[f]);
  const auto step = [&](std::size_t a, std::size_t b) {
    float sum = 0.0F;
    for (std::size_t j = 0; j < capture.skeleton.joint_count(); ++j) {
      sum += glm::length((glm::vec3(m[a][j][3]) - glm::vec3(m[a][0][3])) - (glm::vec3(m[b][j][3]) - glm::vec3(m[b][0][3])));
    }
    return sum / static_cast<float>(capture.skeleton.joint_count());
  };
  float largest = 0.0F;
  for (std::size_t f = 1; f < m.size(); ++f) largest = std::max(largest, step(f - 1, f));
  const float wrap = step(m.size() - 1, 0);
  std::printf("loop: frames %zu to %zu (%.2f s), pose distance %.3f; steps up to %.3f, the wrap %.3f; travel %.1f units, turn %.2f rad a cycle\n",
              loop.first, loop.last, static_cast<double>(loop.last - loop.first) / 30.0, loop.distance, largest, wrap,
              glm::length(looped.travel), looped.turn);
  EXPECT_GE(static_cast<double>(loop.last - loop.first) / 30.0, 0.8);
  EXPECT_LE(wrap, largest);
  EXPECT_LT(loop.distance, largest);  // the frames matched are nearer than two frames in a row
  EXPECT_GT(glm::length(looped.travel), 1.0F);  // a walk cycle moves on
  // One step cycle: at most 1.5 s.
  options.max_seconds = 1.5;
  const Loop cycle = find_loop(capture.skeleton, map, walk, options).value();
  const double seconds = static_cast<double>(cycle.last - cycle.first) / 30.0;
  std::printf("one cycle: frames %zu to %zu (%.2f s), pose distance %.3f\n", cycle.first, cycle.last, seconds, cycle.distance);
  EXPECT_GE(seconds, 0.8);
  EXPECT_LE(seconds, 1.5);
  EXPECT_GE(cycle.distance, loop.distance);  // the best overall is no worse than the best short one
  options.max_seconds = 0.5;
  EXPECT_FALSE(find_loop(capture.skeleton, map, walk, options));
}

TEST(Cleanup, ContactsNeedTheLegs) {
  const skeleton::Character figure = skeleton::read_gltf_character(KINEMA_SHARED_DATA_DIR "/gltf/RiggedFigure/RiggedFigure.gltf").value();
  BoneMap map = read_bone_map_file(KINEMA_SOURCE_DIR "/scenes/mocap/riggedfigure.bone-map.json", figure.skeleton).value();
  map.joint[static_cast<std::size_t>(HumanBone::LeftLowerLeg)] = -1;
  PoseSequence poses;
  poses.frame_time = 1.0 / 30.0;
  poses.frames.assign(3, figure.skeleton.rest_pose());
  auto c = find_foot_contacts(figure.skeleton, map, poses);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("the left leg is not mapped"), std::string::npos) << c.error().message;
}

}  // namespace cleanup_tests
