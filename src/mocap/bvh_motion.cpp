// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// A BVH file as a skeleton and a clip: the joints in file order (depth first already), the OFFSETs
// as the rest translations, and per frame each joint's translation and rotation from its channels.
#include <cmath>

#include "kinema/mocap/bvh.h"

namespace kinema::mocap {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

struct JointFrame {
  glm::dvec3 translation;
  kinema::Quat rotation;
};

// One joint's local transform in one frame: the offset (for the root under RootOffset::Ignored,
// only where it has no position channels) plus the position channels, and the product of the
// rotation channels in the order listed.
JointFrame joint_frame(const Bvh& bvh, std::size_t joint, const double* values, const BvhImportOptions& options) noexcept {
  const BvhJoint& j = bvh.joints[joint];
  JointFrame f{j.offset, kinema::Quat(1.0, 0.0, 0.0, 0.0)};
  bool positioned = false;
  glm::dvec3 position(0.0);
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    const double v = values[bvh.first_channel[joint] + c];
    const int axis = static_cast<int>(j.channels[c]) % 3;
    if (j.channels[c] <= BvhChannel::Zposition) {
      position[axis] = v;
      positioned = true;
    } else {
      const double half = 0.5 * v * kDegree;
      kinema::Quat r(std::cos(half), 0.0, 0.0, 0.0);
      r[axis] = std::sin(half);  // GLM's quaternion components: x, y, z at 0, 1, 2
      f.rotation = f.rotation * r;
    }
  }
  if (positioned) f.translation = (j.parent < 0 && options.root_offset == RootOffset::Ignored) ? position : j.offset + position;
  return f;
}

bool has_position(const BvhJoint& j) noexcept {
  for (const BvhChannel c : j.channels) {
    if (c <= BvhChannel::Zposition) return true;
  }
  return false;
}

bool has_rotation(const BvhJoint& j) noexcept {
  for (const BvhChannel c : j.channels) {
    if (c >= BvhChannel::Xrotation) return true;
  }
  return false;
}

}  // namespace

Result<skeleton::Skeleton> bvh_skeleton(const Bvh& bvh, const BvhImportOptions& options) {
  std::vector<int> index(bvh.joints.size(), -1);
  skeleton::RawSkeleton raw;
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    const BvhJoint& j = bvh.joints[i];
    if (j.end_site && !options.end_sites) continue;
    skeleton::RawJoint r;
    r.name = j.name;
    r.parent = j.parent < 0 ? -1 : index[static_cast<std::size_t>(j.parent)];
    // The rest pose: the OFFSETs (the root's too, even where its channels are absolute).
    r.rest.translation = glm::vec3(j.offset);
    index[i] = static_cast<int>(raw.joints.size());
    r.node_index = index[i];
    raw.joints.push_back(std::move(r));
  }
  return skeleton::Skeleton::build(raw);
}

Result<anim::RawClip> bvh_raw_clip(const Bvh& bvh, const BvhImportOptions& options) {
  if (bvh.frame_count == 0) return fail("the capture has no frames");
  if (!(bvh.frame_time > 0.0) || !std::isfinite(bvh.frame_time)) return fail("the capture's frame time must be above 0 seconds");
  anim::RawClip clip;
  clip.name = "bvh";
  int node = 0;  // the joint's index in bvh_skeleton's skeleton (End Sites optional)
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    const BvhJoint& j = bvh.joints[i];
    if (j.end_site && !options.end_sites) continue;
    const int joint = node++;
    if (j.channels.empty()) continue;
    const bool moves = has_position(j), turns = has_rotation(j);
    anim::RawChannel translation, rotation;
    translation.target = anim::Target{j.name, joint, "translation"};
    translation.track.type = anim::ValueType::Vec3;
    rotation.target = anim::Target{j.name, joint, "rotation"};
    rotation.track.type = anim::ValueType::Rotation;
    if (moves) translation.track.keys.resize(bvh.frame_count);
    if (turns) rotation.track.keys.resize(bvh.frame_count);
    for (std::size_t f = 0; f < bvh.frame_count; ++f) {
      const JointFrame jf = joint_frame(bvh, i, bvh.motion.data() + f * bvh.channel_count, options);
      const double t = static_cast<double>(f) * bvh.frame_time;
      if (moves) {
        anim::RawKey& k = translation.track.keys[f];
        k.time = t;
        k.value = {jf.translation.x, jf.translation.y, jf.translation.z};
      }
      if (turns) {
        anim::RawKey& k = rotation.track.keys[f];
        k.time = t;
        k.value = {jf.rotation.x, jf.rotation.y, jf.rotation.z, jf.rotation.w};
      }
    }
    if (moves) clip.channels.push_back(std::move(translation));
    if (turns) clip.channels.push_back(std::move(rotation));
  }
  clip.duration = static_cast<double>(bvh.frame_count - 1) * bvh.frame_time;
  return clip;
}

Result<MotionCapture> to_motion_capture(const Bvh& bvh, const BvhImportOptions& options) {
  auto raw = bvh_raw_clip(bvh, options);
  if (!raw) return tl::unexpected(raw.error());
  auto s = bvh_skeleton(bvh, options);
  if (!s) return tl::unexpected(s.error());
  auto clip = anim::Clip::build(*raw);
  if (!clip) return tl::unexpected(clip.error());
  MotionCapture m;
  m.skeleton = std::move(*s);
  m.clip = std::move(*clip);
  m.frame_time = bvh.frame_time;
  m.frame_count = bvh.frame_count;
  return m;
}

void scale_lengths(Bvh& bvh, double factor) noexcept {
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    BvhJoint& j = bvh.joints[i];
    j.offset *= factor;
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      if (j.channels[c] > BvhChannel::Zposition) continue;
      for (std::size_t f = 0; f < bvh.frame_count; ++f) bvh.motion[f * bvh.channel_count + bvh.first_channel[i] + c] *= factor;
    }
  }
}

void frame_pose(const Bvh& bvh, std::size_t frame, const BvhImportOptions& options, const skeleton::Skeleton& skeleton, skeleton::Pose& pose) {
  pose = skeleton.rest_pose();
  const double* values = bvh.motion.data() + frame * bvh.channel_count;
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    const int j = skeleton.find(bvh.joints[i].name);
    if (j < 0) continue;
    const JointFrame jf = joint_frame(bvh, i, values, options);
    pose.translation[static_cast<std::size_t>(j)] = glm::vec3(jf.translation);
    pose.rotation[static_cast<std::size_t>(j)] = glm::quat(glm::normalize(jf.rotation));
  }
}

}  // namespace kinema::mocap
