// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/cleanup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <tuple>

#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/ik_two_bone.h"
#include "kinema/skeleton/pose.h"

namespace kinema::mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A second-order Butterworth low-pass by the bilinear transform (prewarped at the cutoff).
struct Biquad {
  double b0, b1, b2, a1, a2;
  Biquad(double cutoff, double sample_rate) {
    const double k = std::tan(kPi * cutoff / sample_rate);
    const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
    b0 = k * k * norm;
    b1 = 2.0 * b0;
    b2 = b0;
    a1 = 2.0 * (k * k - 1.0) * norm;
    a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  }
  // In place, one direction, starting from rest at the first value.
  void run(std::vector<double>& x) const {
    double x1 = x.front(), x2 = x.front(), y1 = x.front(), y2 = x.front();
    for (double& v : x) {
      const double y = b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = v;
      y2 = y1;
      y1 = y;
      v = y;
    }
  }
};

// Forwards and backwards (no lag), the ends padded by odd reflection (2 x0 - x[k]).
void filtfilt(const Biquad& f, std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 3) return;
  const std::size_t pad = std::min<std::size_t>(n - 1, 24);
  std::vector<double> p;
  p.reserve(n + 2 * pad);
  for (std::size_t k = pad; k >= 1; --k) p.push_back(2.0 * x.front() - x[k]);
  p.insert(p.end(), x.begin(), x.end());
  for (std::size_t k = 1; k <= pad; ++k) p.push_back(2.0 * x.back() - x[n - 1 - k]);
  f.run(p);
  std::reverse(p.begin(), p.end());
  f.run(p);
  std::reverse(p.begin(), p.end());
  std::copy(p.begin() + static_cast<std::ptrdiff_t>(pad), p.begin() + static_cast<std::ptrdiff_t>(pad + n), x.begin());
}

glm::dvec3 quat_log(const glm::dquat& q) {
  const glm::dvec3 v(q.x, q.y, q.z);
  const double s = glm::length(v);
  if (s < 1e-12) return v * 2.0;
  return v * (2.0 * std::atan2(s, q.w) / s);
}

glm::dquat quat_exp(const glm::dvec3& v) {
  const double angle = glm::length(v);
  if (angle < 1e-12) return glm::normalize(glm::dquat(1.0, 0.5 * v.x, 0.5 * v.y, 0.5 * v.z));
  const glm::dvec3 axis = v / angle;
  const double s = std::sin(0.5 * angle);
  return glm::dquat(std::cos(0.5 * angle), axis.x * s, axis.y * s, axis.z * s);
}

std::vector<std::vector<glm::mat4>> models(const skeleton::Skeleton& s, const PoseSequence& poses) {
  std::vector<std::vector<glm::mat4>> m(poses.frames.size(), std::vector<glm::mat4>(s.joint_count()));
  for (std::size_t f = 0; f < poses.frames.size(); ++f) skeleton::local_to_model(s, poses.frames[f], m[f]);
  return m;
}


Status check_legs(const skeleton::Skeleton& s, const BoneMap& map) {
  for (const auto& [upper, lower, foot, name] : {std::tuple{HumanBone::LeftUpperLeg, HumanBone::LeftLowerLeg, HumanBone::LeftFoot, "left"},
                                                  std::tuple{HumanBone::RightUpperLeg, HumanBone::RightLowerLeg, HumanBone::RightFoot, "right"}}) {
    if (map[upper] < 0 || map[lower] < 0 || map[foot] < 0) return fail(std::string("the ") + name + " leg is not mapped (upper leg, lower leg and foot are needed)");
    const std::array<int, 3> chain = {map[upper], map[lower], map[foot]};
    if (!skeleton::validate_chain(s, skeleton::IkChain(chain))) {
      return fail(std::string("the ") + name + " leg's upper leg, lower leg and foot are not parent and child in turn");
    }
  }
  if (map[HumanBone::Hips] < 0) return fail("the hips are not mapped");
  return {};
}

}  // namespace

Result<PoseSequence> sample_poses(const skeleton::Skeleton& skeleton, const anim::Clip& clip, double frame_time) {
  if (!(frame_time > 0.0) || !std::isfinite(frame_time)) return fail("sample_poses: the frame time must be above 0 seconds");
  const double duration = std::max(0.0, clip.duration());
  const double frames = std::floor(duration / frame_time + 1e-6) + 1.0;
  if (frames > 1e7) return fail("sample_poses: more than 10 million frames");
  PoseSequence out;
  out.frame_time = frame_time;
  out.frames.resize(static_cast<std::size_t>(frames));
  skeleton::ClipSampler sampler(skeleton, clip);
  for (std::size_t f = 0; f < out.frames.size(); ++f) sampler.sample(std::min(static_cast<double>(f) * frame_time, duration), out.frames[f]);
  return out;
}

anim::RawClip to_raw_clip(const skeleton::Skeleton& skeleton, const PoseSequence& poses) {
  anim::RawClip clip;
  clip.name = "cleaned";
  const std::size_t n = skeleton.joint_count();
  for (std::size_t j = 0; j < n; ++j) {
    const int node = skeleton.node_index()[j];
    bool moves = skeleton.parents()[j] < 0;
    for (const skeleton::Pose& p : poses.frames) {
      moves = moves || glm::length(p.translation[j] - poses.frames.front().translation[j]) > 1e-7F * std::max(1.0F, glm::length(p.translation[j]));
    }
    anim::RawChannel rotation;
    rotation.target = anim::Target{skeleton.names()[j], node, "rotation"};
    rotation.track.type = anim::ValueType::Rotation;
    anim::RawChannel translation;
    translation.target = anim::Target{skeleton.names()[j], node, "translation"};
    translation.track.type = anim::ValueType::Vec3;
    for (std::size_t f = 0; f < poses.frames.size(); ++f) {
      const double t = static_cast<double>(f) * poses.frame_time;
      const glm::quat& q = poses.frames[f].rotation[j];
      anim::RawKey k;
      k.time = t;
      k.value = {q.x, q.y, q.z, q.w};
      rotation.track.keys.push_back(std::move(k));
      if (moves) {
        const glm::vec3& p = poses.frames[f].translation[j];
        anim::RawKey kt;
        kt.time = t;
        kt.value = {p.x, p.y, p.z};
        translation.track.keys.push_back(std::move(kt));
      }
    }
    clip.channels.push_back(std::move(rotation));
    if (moves) clip.channels.push_back(std::move(translation));
  }
  clip.duration = poses.frames.empty() ? 0.0 : static_cast<double>(poses.frames.size() - 1) * poses.frame_time;
  return clip;
}

double low_pass_gain(double frequency, double cutoff, double sample_rate) noexcept {
  const double r = std::tan(kPi * frequency / sample_rate) / std::tan(kPi * cutoff / sample_rate);
  return 1.0 / (1.0 + r * r * r * r);
}

Status filter_poses(const skeleton::Skeleton& skeleton, PoseSequence& poses, double cutoff) {
  if (!(poses.frame_time > 0.0)) return fail("filter_poses: the sequence has no frame time");
  const double rate = 1.0 / poses.frame_time;
  if (!(cutoff > 0.0) || !(cutoff < 0.5 * rate)) {
    return fail("filter_poses: the cutoff must be above 0 and below half the frame rate (" + std::to_string(0.5 * rate) + " Hz)");
  }
  const std::size_t frames = poses.frames.size();
  if (frames < 3) return {};
  const Biquad filter(cutoff, rate);
  std::vector<double> x(frames);
  const skeleton::Pose& rest = skeleton.rest_pose();
  for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
    for (int c = 0; c < 3; ++c) {
      for (std::size_t f = 0; f < frames; ++f) x[f] = poses.frames[f].translation[j][c];
      filtfilt(filter, x);
      for (std::size_t f = 0; f < frames; ++f) poses.frames[f].translation[j][c] = static_cast<float>(x[f]);
    }
    // Rotations relative to the rest, each in the previous frame's hemisphere, as rotation vectors.
    std::vector<glm::dvec3> v(frames);
    const glm::dquat r0 = glm::conjugate(glm::dquat(rest.rotation[j]));
    glm::dquat previous(1.0, 0.0, 0.0, 0.0);
    for (std::size_t f = 0; f < frames; ++f) {
      glm::dquat rel = r0 * glm::dquat(poses.frames[f].rotation[j]);
      if (glm::dot(rel, previous) < 0.0) rel = -rel;
      previous = rel;
      v[f] = quat_log(rel);
      // Past a whole turn the logarithm jumps to the equivalent vector the other way round: of the
      // vectors along the same axis that differ by whole turns, the one nearest the last frame's.
      const double angle = glm::length(v[f]);
      if (f > 0 && angle > 1e-9) {
        const glm::dvec3 axis = v[f] / angle;
        glm::dvec3 best = v[f];
        for (int turns = -2; turns <= 2; ++turns) {
          const glm::dvec3 c = axis * (angle + 2.0 * kPi * turns);
          if (glm::length(c - v[f - 1]) < glm::length(best - v[f - 1])) best = c;
        }
        v[f] = best;
      }
    }
    for (int c = 0; c < 3; ++c) {
      for (std::size_t f = 0; f < frames; ++f) x[f] = v[f][c];
      filtfilt(filter, x);
      for (std::size_t f = 0; f < frames; ++f) v[f][c] = x[f];
    }
    const glm::dquat r = glm::dquat(rest.rotation[j]);
    for (std::size_t f = 0; f < frames; ++f) poses.frames[f].rotation[j] = glm::quat(glm::normalize(r * quat_exp(v[f])));
  }
  return {};
}

Result<FootContacts> find_foot_contacts(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses,
                                        const ContactOptions& options) {
  if (auto ok = check_legs(skeleton, map); !ok) return tl::unexpected(ok.error());
  if (!(poses.frame_time > 0.0)) return fail("find_foot_contacts: the sequence has no frame time");
  const auto m = models(skeleton, poses);
  std::vector<glm::mat4> rest(skeleton.joint_count());
  skeleton::local_to_model(skeleton, skeleton.rest_pose(), rest);
  const int feet[2] = {map[HumanBone::LeftFoot], map[HumanBone::RightFoot]};
  const float hip_height = skeleton::model_position(rest, map[HumanBone::Hips]).y - std::min(skeleton::model_position(rest, feet[0]).y, skeleton::model_position(rest, feet[1]).y);
  const float height = options.height >= 0.0F ? options.height : 0.08F * hip_height;
  const float speed = options.speed >= 0.0F ? options.speed : 0.4F * hip_height;
  FootContacts out;
  out.ground = 1e30F;
  for (const auto& frame : m)
    for (const int foot : feet) out.ground = std::min(out.ground, skeleton::model_position(frame, foot).y);
  const std::size_t n = m.size();
  out.on.assign(2, std::vector<char>(n, 0));
  for (std::size_t k = 0; k < 2; ++k) {
    bool planted = false;
    for (std::size_t f = 0; f < n; ++f) {
      const std::size_t a = f == 0 ? 0 : f - 1, b = std::min(n - 1, f + 1);
      const float v = b > a ? glm::length(skeleton::model_position(m[b], feet[k]) - skeleton::model_position(m[a], feet[k])) / static_cast<float>(static_cast<double>(b - a) * poses.frame_time) : 0.0F;
      const float h = skeleton::model_position(m[f], feet[k]).y - out.ground;
      if (planted) {
        planted = !(h > 1.5F * height || v > 2.0F * speed);
      } else {
        planted = h < height && v < speed;
      }
      out.on[k][f] = planted ? 1 : 0;
    }
  }
  return out;
}

float foot_skate(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses, const FootContacts& contacts) {
  const auto m = models(skeleton, poses);
  const int feet[2] = {map[HumanBone::LeftFoot], map[HumanBone::RightFoot]};
  float worst = 0.0F;
  for (std::size_t k = 0; k < 2 && k < contacts.on.size(); ++k) {
    glm::vec3 start(0.0F);
    for (std::size_t f = 0; f < m.size() && f < contacts.on[k].size(); ++f) {
      if (!contacts.on[k][f]) continue;
      const glm::vec3 p = skeleton::model_position(m[f], feet[k]);
      if (f == 0 || !contacts.on[k][f - 1]) start = p;
      worst = std::max(worst, glm::length(glm::vec2(p.x - start.x, p.z - start.z)));
    }
  }
  return worst;
}

Status remove_foot_skate(const skeleton::Skeleton& skeleton, const BoneMap& map, PoseSequence& poses, const FootContacts& contacts, int blend) {
  if (auto ok = check_legs(skeleton, map); !ok) return ok;
  if (blend < 0) return fail("remove_foot_skate: blend must be 0 or more frames");
  const std::size_t n = poses.frames.size();
  if (contacts.on.size() != 2 || contacts.on[0].size() != n || contacts.on[1].size() != n) {
    return fail("remove_foot_skate: the contacts are not this sequence's (" + std::to_string(n) + " frames)");
  }
  const auto original = models(skeleton, poses);
  const std::array<int, 3> legs[2] = {{map[HumanBone::LeftUpperLeg], map[HumanBone::LeftLowerLeg], map[HumanBone::LeftFoot]},
                                      {map[HumanBone::RightUpperLeg], map[HumanBone::RightLowerLeg], map[HumanBone::RightFoot]}};
  // Per foot and frame: the weight of the anchor and the anchor (horizontal; the height stays the frame's own).
  std::vector<glm::mat4> model(skeleton.joint_count());
  for (std::size_t k = 0; k < 2; ++k) {
    std::vector<float> weight(n, 0.0F);
    std::vector<glm::vec2> anchor(n, glm::vec2(0.0F));
    for (std::size_t f = 0; f < n; ++f) {
      if (!contacts.on[k][f] || (f > 0 && contacts.on[k][f - 1])) continue;
      std::size_t end = f;
      while (end < n && contacts.on[k][end]) ++end;
      const glm::vec3 p = skeleton::model_position(original[f], legs[k][2]);
      const glm::vec2 hold(p.x, p.z);
      const auto set = [&](std::ptrdiff_t g, float w) {
        if (g < 0 || g >= static_cast<std::ptrdiff_t>(n)) return;
        const auto i = static_cast<std::size_t>(g);
        if (w >= weight[i]) {
          weight[i] = w;
          anchor[i] = hold;
        }
      };
      for (std::size_t g = f; g < end; ++g) set(static_cast<std::ptrdiff_t>(g), 1.0F);
      for (int b = 1; b <= blend; ++b) {
        const float w = 1.0F - static_cast<float>(b) / static_cast<float>(blend + 1);
        set(static_cast<std::ptrdiff_t>(f) - b, w);
        set(static_cast<std::ptrdiff_t>(end) - 1 + b, w);
      }
    }
    for (std::size_t f = 0; f < n; ++f) {
      if (!(weight[f] > 0.0F)) continue;
      skeleton::Pose& pose = poses.frames[f];
      skeleton::local_to_model(skeleton, pose, model);
      const glm::vec3 now = skeleton::model_position(model, legs[k][2]);
      const glm::vec3 goal(now.x + weight[f] * (anchor[f].x - now.x), now.y, now.z + weight[f] * (anchor[f].y - now.z));
      const glm::vec3 root = skeleton::model_position(model, legs[k][0]);
      const glm::vec3 axis = now - root, mid = skeleton::model_position(model, legs[k][1]) - root;
      skeleton::TwoBoneSettings settings;
      if (glm::dot(axis, axis) > 0.0F) settings.pole = mid - (glm::dot(mid, axis) / glm::dot(axis, axis)) * axis;
      const glm::quat foot_rotation = skeleton::model_rotation(model, legs[k][2]);
      (void)skeleton::solve_two_bone(skeleton, skeleton::IkChain(legs[k]), skeleton::IkGoal(goal, foot_rotation), settings, pose, model);
    }
  }
  return {};
}

namespace {

// The heading of a rotation about +y: where it takes +z, projected on the ground.
float heading(const glm::quat& q) {
  const glm::vec3 f = q * glm::vec3(0.0F, 0.0F, 1.0F);
  return std::atan2(f.x, f.z);
}

// Moves and turns the hips of one pose in model space: their model position to `position`, their
// model rotation turned by `turn` about +y, through their parent's model matrix.
void place_hips(const skeleton::Skeleton& s, int hips, skeleton::Pose& pose, const std::vector<glm::mat4>& model, const glm::vec3& position,
                const glm::quat& turn) {
  const int parent = s.parents()[static_cast<std::size_t>(hips)];
  const glm::mat4 parent_model = parent < 0 ? glm::mat4(1.0F) : model[static_cast<std::size_t>(parent)];
  const glm::quat parent_rotation = parent < 0 ? glm::quat(1.0F, 0.0F, 0.0F, 0.0F) : skeleton::model_rotation(model, parent);
  const auto h = static_cast<std::size_t>(hips);
  pose.translation[h] = glm::vec3(glm::inverse(parent_model) * glm::vec4(position, 1.0F));
  const glm::quat world = parent_rotation * pose.rotation[h];
  pose.rotation[h] = glm::normalize(glm::conjugate(parent_rotation) * (turn * world));
}

}  // namespace

Result<RootMotion> extract_root_motion(const skeleton::Skeleton& skeleton, const BoneMap& map, PoseSequence& poses, bool turn) {
  const int hips = map[HumanBone::Hips];
  if (hips < 0 || hips >= static_cast<int>(skeleton.joint_count())) return fail("extract_root_motion: the hips are not mapped");
  RootMotion out;
  if (poses.frames.empty()) return out;
  std::vector<glm::mat4> model(skeleton.joint_count());
  skeleton::local_to_model(skeleton, poses.frames[0], model);
  const glm::vec3 start = skeleton::model_position(model, hips);
  const float start_heading = heading(skeleton::model_rotation(model, hips));
  for (skeleton::Pose& pose : poses.frames) {
    skeleton::local_to_model(skeleton, pose, model);
    const glm::vec3 p = skeleton::model_position(model, hips);
    const glm::vec3 offset(p.x - start.x, 0.0F, p.z - start.z);
    float yaw = turn ? heading(skeleton::model_rotation(model, hips)) - start_heading : 0.0F;
    if (!out.yaw.empty()) {  // continuous across the heading's wrap at half a turn
      const float last = out.yaw.back();
      yaw = last + std::remainder(yaw - last, 2.0F * static_cast<float>(kPi));
    }
    out.offset.push_back(offset);
    out.yaw.push_back(yaw);
    place_hips(skeleton, hips, pose, model, p - offset, glm::angleAxis(-yaw, glm::vec3(0.0F, 1.0F, 0.0F)));
  }
  return out;
}

Status apply_root_motion(const skeleton::Skeleton& skeleton, const BoneMap& map, PoseSequence& poses, const RootMotion& motion) {
  const int hips = map[HumanBone::Hips];
  if (hips < 0 || hips >= static_cast<int>(skeleton.joint_count())) return fail("apply_root_motion: the hips are not mapped");
  if (motion.offset.size() != poses.frames.size() || motion.yaw.size() != poses.frames.size()) {
    return fail("apply_root_motion: the motion has " + std::to_string(motion.offset.size()) + " frames, the sequence " + std::to_string(poses.frames.size()));
  }
  std::vector<glm::mat4> model(skeleton.joint_count());
  for (std::size_t f = 0; f < poses.frames.size(); ++f) {
    skeleton::local_to_model(skeleton, poses.frames[f], model);
    place_hips(skeleton, hips, poses.frames[f], model, skeleton::model_position(model, hips) + motion.offset[f], glm::angleAxis(motion.yaw[f], glm::vec3(0.0F, 1.0F, 0.0F)));
  }
  return {};
}

namespace {

// Every joint's position relative to the hips' spot on the ground and heading, frame by frame.
std::vector<std::vector<glm::vec3>> hips_relative(const skeleton::Skeleton& s, int hips, const PoseSequence& poses) {
  std::vector<std::vector<glm::vec3>> out(poses.frames.size(), std::vector<glm::vec3>(s.joint_count()));
  std::vector<glm::mat4> m(s.joint_count());
  for (std::size_t f = 0; f < poses.frames.size(); ++f) {
    skeleton::local_to_model(s, poses.frames[f], m);
    const glm::vec3 h = skeleton::model_position(m, hips);
    const glm::quat back = glm::angleAxis(-heading(skeleton::model_rotation(m, hips)), glm::vec3(0.0F, 1.0F, 0.0F));
    for (std::size_t j = 0; j < s.joint_count(); ++j) {
      const glm::vec3 p = skeleton::model_position(m, static_cast<int>(j));
      out[f][j] = back * glm::vec3(p.x - h.x, p.y, p.z - h.z);
    }
  }
  return out;
}

float pose_distance(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  float sum = 0.0F;
  for (std::size_t j = 0; j < a.size(); ++j) sum += glm::length(a[j] - b[j]);
  return a.empty() ? 0.0F : sum / static_cast<float>(a.size());
}

}  // namespace

Result<Loop> find_loop(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses, const LoopOptions& options) {
  const int hips = map[HumanBone::Hips];
  if (hips < 0) return fail("find_loop: the hips are not mapped");
  if (!(poses.frame_time > 0.0)) return fail("find_loop: the sequence has no frame time");
  if (options.window < 1) return fail("find_loop: the window must be at least 1 frame");
  const auto n = poses.frames.size();
  const auto shortest = static_cast<std::size_t>(std::ceil(options.min_seconds / poses.frame_time));
  if (options.max_seconds < 0.0 || (options.max_seconds > 0.0 && options.max_seconds < options.min_seconds)) {
    return fail("find_loop: max_seconds must be 0 (any) or at least min_seconds");
  }
  const std::size_t longest = options.max_seconds > 0.0 ? static_cast<std::size_t>(std::floor(options.max_seconds / poses.frame_time)) : n;
  const auto w = static_cast<std::size_t>(options.window);
  if (n < shortest + w + 1) return fail("find_loop: the sequence (" + std::to_string(n) + " frames) is shorter than the shortest loop and its window");
  if (n > 20000) return fail("find_loop: more than 20000 frames (compare a resampled sequence)");
  const auto rel = hips_relative(skeleton, hips, poses);
  Loop best;
  best.distance = 1e30F;
  for (std::size_t i = 0; i + shortest + w <= n; ++i) {
    for (std::size_t j = i + shortest; j + w <= n && j - i <= longest; ++j) {
      float d = 0.0F;
      for (std::size_t k = 0; k < w && d < best.distance * static_cast<float>(w); ++k) d += pose_distance(rel[i + k], rel[j + k]);
      d /= static_cast<float>(w);
      if (d < best.distance) best = Loop{i, j, d};
    }
  }
  return best;
}

Result<LoopedSequence> make_loop(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses, const Loop& loop, int blend) {
  if (!(loop.first < loop.last && loop.last < poses.frames.size())) return fail("make_loop: the loop's frames are not in the sequence");
  if (blend < 0) return fail("make_loop: blend must be 0 or more frames");
  PoseSequence in_place = poses;
  auto motion = extract_root_motion(skeleton, map, in_place, true);
  if (!motion) return tl::unexpected(motion.error());
  LoopedSequence out;
  out.poses.frame_time = poses.frame_time;
  out.poses.frames.assign(in_place.frames.begin() + static_cast<std::ptrdiff_t>(loop.first), in_place.frames.begin() + static_cast<std::ptrdiff_t>(loop.last));
  out.travel = motion->offset[loop.last] - motion->offset[loop.first];
  out.turn = motion->yaw[loop.last] - motion->yaw[loop.first];
  // The seam: frame last - k eased towards frame first - k (the loop's wrap then steps from a frame
  // like first - 1 to first).
  const auto length = loop.last - loop.first;
  const auto k_max = std::min<std::size_t>({static_cast<std::size_t>(blend), loop.first, length});
  for (std::size_t k = 1; k <= k_max; ++k) {
    const float t = 1.0F - static_cast<float>(k - 1) / static_cast<float>(k_max + 1);
    skeleton::Pose& p = out.poses.frames[length - k];
    const skeleton::Pose& q = in_place.frames[loop.first - k];
    for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
      p.translation[j] += t * (q.translation[j] - p.translation[j]);
      p.rotation[j] = glm::normalize(glm::slerp(p.rotation[j], q.rotation[j], t));
      p.scale[j] += t * (q.scale[j] - p.scale[j]);
    }
  }
  return out;
}

}  // namespace kinema::mocap
