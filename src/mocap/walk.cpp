// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/walk.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kinema/core/portable_math.h"
#include "kinema/mocap/cleanup.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/ik_two_bone.h"
#include "kinema/skeleton/pose.h"

namespace kinema::mocap {
namespace {

// The figure's proportions (metres): an adult of about 1.75 m.
constexpr float kAnkleHeight = 0.08F;  // the ankle joint above the ground, the foot flat
constexpr float kHipDrop = 0.06F;      // the hip joints below the hips
constexpr float kHipWidth = 0.09F;     // each hip joint beside the hips
constexpr float kThigh = 0.42F, kShin = 0.42F;
constexpr float kBob = 0.03F;          // the hips' rise and fall about their mean height
constexpr float kMidStanceReach = 0.965F;  // the stance leg's hip-ankle distance at mid-stance over its length

struct JointSpec {
  const char* name;
  const char* parent;
  glm::vec3 offset;
};

// Depth-first, each parent before its children (BVH's order).
constexpr float kLegLength = kThigh + kShin;
const JointSpec kJoints[] = {
    {"Hips", nullptr, {0.0F, kAnkleHeight + kHipDrop + kLegLength, 0.0F}},
    {"LeftUpLeg", "Hips", {kHipWidth, -kHipDrop, 0.0F}},
    {"LeftLeg", "LeftUpLeg", {0.0F, -kThigh, 0.0F}},
    {"LeftFoot", "LeftLeg", {0.0F, -kShin, 0.0F}},
    {"LeftToeBase", "LeftFoot", {0.0F, -0.06F, 0.12F}},
    {"LeftToeBase_End", "LeftToeBase", {0.0F, -0.02F, 0.06F}},
    {"RightUpLeg", "Hips", {-kHipWidth, -kHipDrop, 0.0F}},
    {"RightLeg", "RightUpLeg", {0.0F, -kThigh, 0.0F}},
    {"RightFoot", "RightLeg", {0.0F, -kShin, 0.0F}},
    {"RightToeBase", "RightFoot", {0.0F, -0.06F, 0.12F}},
    {"RightToeBase_End", "RightToeBase", {0.0F, -0.02F, 0.06F}},
    {"LowerBack", "Hips", {0.0F, 0.08F, 0.0F}},
    {"Spine", "LowerBack", {0.0F, 0.14F, 0.0F}},
    {"Spine1", "Spine", {0.0F, 0.14F, 0.0F}},
    {"Neck", "Spine1", {0.0F, 0.16F, 0.0F}},
    {"Head", "Neck", {0.0F, 0.10F, 0.0F}},
    {"Head_End", "Head", {0.0F, 0.16F, 0.0F}},
    {"LeftShoulder", "Spine1", {0.03F, 0.13F, 0.0F}},
    {"LeftArm", "LeftShoulder", {0.14F, 0.0F, 0.0F}},
    {"LeftForeArm", "LeftArm", {0.27F, 0.0F, 0.0F}},
    {"LeftHand", "LeftForeArm", {0.25F, 0.0F, 0.0F}},
    {"LeftHand_End", "LeftHand", {0.09F, 0.0F, 0.0F}},
    {"RightShoulder", "Spine1", {-0.03F, 0.13F, 0.0F}},
    {"RightArm", "RightShoulder", {-0.14F, 0.0F, 0.0F}},
    {"RightForeArm", "RightArm", {-0.27F, 0.0F, 0.0F}},
    {"RightHand", "RightForeArm", {-0.25F, 0.0F, 0.0F}},
    {"RightHand_End", "RightHand", {-0.09F, 0.0F, 0.0F}},
};

Result<skeleton::Skeleton> walker() {
  skeleton::RawSkeleton raw;
  for (const JointSpec& j : kJoints) {
    skeleton::RawJoint joint;
    joint.name = j.name;
    joint.rest.translation = j.offset;
    for (std::size_t p = 0; j.parent != nullptr && p < raw.joints.size(); ++p) {
      if (raw.joints[p].name == j.parent) joint.parent = static_cast<int>(p);
    }
    raw.joints.push_back(std::move(joint));
  }
  return skeleton::Skeleton::build(raw);
}

// Portable trigonometry throughout: the walk is the same bits natively and in wasm.
glm::quat about(const glm::vec3& axis, double radians) { return portable::angle_axis(static_cast<float>(radians), axis); }
double sine(double x) { return portable::sin(static_cast<float>(x)); }
double cosine(double x) { return portable::cos(static_cast<float>(x)); }

// Where foot f is in its cycle at time t: the cycle's index and the phase in [0, 1) (0: touch-down).
struct FootPhase {
  double cycle;
  double phase;
};
FootPhase foot_phase(const WalkSettings& s, int foot, double t) {
  const double u = t / s.cycle - (foot == 0 ? 0.0 : 0.5);
  const double k = std::floor(u);
  return {k, u - k};
}

// The ankle's goal: planted one stride apart, swung on a cycloid; and the foot's pitch.
struct FootGoal {
  glm::vec3 ankle;
  double pitch;  // radians about +x (toes down)
};
FootGoal foot_goal(const WalkSettings& s, int foot, double t) {
  const double stride = s.speed * s.cycle;
  const FootPhase p = foot_phase(s, foot, t);
  const double offset = foot == 0 ? 0.0 : 0.5;
  // Planted at touch-down of cycle k half a stance ahead of the hips.
  double z = (p.cycle + offset) * stride + 0.5 * s.duty * stride;
  double y = kAnkleHeight;
  double pitch = 0.0;
  if (p.phase >= s.duty) {
    const double u = (p.phase - s.duty) / (1.0 - s.duty);  // through the swing, 0 to 1
    const double tau = 2.0 * glm::pi<double>();
    z += stride * (u - sine(tau * u) / tau);
    y += s.step_height * 0.5 * (1.0 - cosine(tau * u));
    pitch = 0.35 * sine(tau * u);  // heel up after lift-off, toes up before touch-down
  }
  const float x = foot == 0 ? kHipWidth + 0.01F : -kHipWidth - 0.01F;
  return {glm::vec3(x, static_cast<float>(y), static_cast<float>(z)), pitch};
}

Status check_settings(const WalkSettings& s) {
  const auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; };
  if (!in(s.speed, 0.0, 5.0)) return fail("walk settings: speed must be above 0 and at most 5 m/s");
  if (!in(s.cycle, 0.2, 5.0)) return fail("walk settings: cycle must be above 0.2 and at most 5 s");
  if (!(s.duty > 0.5 && s.duty < 1.0)) return fail("walk settings: duty must be above 0.5 (both feet down in turn) and below 1");
  if (!in(s.seconds, 0.0, 600.0)) return fail("walk settings: seconds must be above 0 and at most 600");
  if (!in(s.fps, 0.0, 1000.0)) return fail("walk settings: fps must be above 0 and at most 1000");
  if (!(std::isfinite(s.step_height) && s.step_height >= 0.0 && s.step_height <= 0.4)) return fail("walk settings: step_height must be from 0 to 0.4 m");
  // At touch-down the stance ankle is half a stance ahead of the hips, the hips near their lowest.
  const double ahead = 0.5 * s.duty * s.speed * s.cycle;
  const double low = kMidStanceReach * kLegLength - 2.0 * kBob;
  const double reach = 0.995 * kLegLength;
  if (std::hypot(ahead, low, 0.01) > reach) {
    char message[200];
    std::snprintf(message, sizeof message, "walk settings: speed x cycle x duty (%.3g m, the hips' travel while a foot is down) must be below %.3g m for these legs",
                  2.0 * ahead, 2.0 * std::sqrt(reach * reach - low * low - 0.01 * 0.01));
    return fail(message);
  }
  return {};
}

}  // namespace

bool walk_foot_planted(const WalkSettings& settings, int foot, double t) noexcept { return foot_phase(settings, foot, t).phase < settings.duty; }

Result<MotionCapture> procedural_walk(const WalkSettings& s) {
  if (auto ok = check_settings(s); !ok) return tl::unexpected(ok.error());
  auto built = walker();
  if (!built) return tl::unexpected(built.error());
  const skeleton::Skeleton& sk = *built;
  const auto at = [&](const char* name) { return sk.find(name); };
  const int hips = at("Hips"), lower_back = at("LowerBack"), spine1 = at("Spine1"), neck = at("Neck");
  const std::array<std::array<int, 3>, 2> legs = {{{at("LeftUpLeg"), at("LeftLeg"), at("LeftFoot")}, {at("RightUpLeg"), at("RightLeg"), at("RightFoot")}}};
  const std::array<std::array<int, 2>, 2> arms = {{{at("LeftArm"), at("LeftForeArm")}, {at("RightArm"), at("RightForeArm")}}};
  const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);

  PoseSequence poses;
  poses.frame_time = 1.0 / s.fps;
  poses.frames.resize(static_cast<std::size_t>(std::floor(s.seconds * s.fps + 1e-6)) + 1);
  std::vector<glm::mat4> model(sk.joint_count());
  // The hips' mean height: the stance hip joint kMidStanceReach of the leg above the ankle at mid-stance.
  const double mean = kAnkleHeight + kHipDrop + kMidStanceReach * kLegLength - kBob;
  for (std::size_t f = 0; f < poses.frames.size(); ++f) {
    const double t = static_cast<double>(f) * poses.frame_time;
    const double phase = t / s.cycle - std::floor(t / s.cycle);  // the left foot's
    const double tau = 2.0 * glm::pi<double>();
    const double gait = tau * phase;
    skeleton::Pose& pose = poses.frames[f];
    pose = sk.rest_pose();
    // The hips: lowest in double support (just after each touch-down), over the stance foot, turned
    // forward on the swinging leg's side.
    const double double_support = 0.5 * (s.duty - 0.5);
    const double sway = 0.02 * sine(gait - tau * double_support);
    const double height = mean - kBob * cosine(2.0 * (gait - tau * double_support));
    const auto h = static_cast<std::size_t>(hips);
    pose.translation[h] = glm::vec3(static_cast<float>(sway), static_cast<float>(height), static_cast<float>(s.speed * t));
    const double yaw = -0.08 * cosine(gait);  // the left hip forward at the left touch-down
    pose.rotation[h] = about(y, yaw);
    pose.rotation[static_cast<std::size_t>(lower_back)] = about(y, -0.5 * yaw) * about(x, 0.06);
    pose.rotation[static_cast<std::size_t>(spine1)] = about(y, -0.7 * yaw);
    pose.rotation[static_cast<std::size_t>(neck)] = about(y, 0.2 * yaw) * about(x, -0.06);
    // The arms down at the sides, swinging against the legs (the left arm back as the left foot lands).
    for (int side = 0; side < 2; ++side) {
      const double down = side == 0 ? -1.4 : 1.4;
      const double swing = (side == 0 ? 0.3 : -0.3) * cosine(gait);
      const glm::quat arm = about(x, swing) * about(z, down);
      const glm::quat forearm = about(x, swing - 0.3 - 0.1 * sine(gait + (side == 0 ? 0.0 : 0.5 * tau))) * about(z, down);
      pose.rotation[static_cast<std::size_t>(arms[side][0])] = arm;
      pose.rotation[static_cast<std::size_t>(arms[side][1])] = glm::inverse(arm) * forearm;
    }
    // The legs onto the feet's goals, knees forward, feet level in stance.
    skeleton::local_to_model(sk, pose, model);
    skeleton::TwoBoneSettings two_bone;
    two_bone.pole = z;
    for (int foot = 0; foot < 2; ++foot) {
      const FootGoal g = foot_goal(s, foot, t);
      const skeleton::IkChain chain(legs[static_cast<std::size_t>(foot)]);
      skeleton::solve_two_bone(sk, chain, skeleton::IkGoal(g.ankle, about(x, g.pitch)), two_bone, pose, model);
    }
  }
  anim::RawClip raw = to_raw_clip(sk, poses);
  raw.name = "walk";
  auto clip = anim::Clip::build(raw);
  if (!clip) return tl::unexpected(clip.error());
  MotionCapture out;
  out.skeleton = std::move(*built);
  out.clip = std::move(*clip);
  out.frame_time = poses.frame_time;
  out.frame_count = poses.frames.size();
  return out;
}

}  // namespace kinema::mocap
