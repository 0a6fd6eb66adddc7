// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Retargeting by world rotation changes. For a bone mapped in both skeletons, with rest world
// rotations S0 (source) and T0 (target) and A the shortest rotation taking the source bone's rest
// direction onto the target bone's, the target's world rotation when the source's is S is
//   T = (S S0^-1) A^-1 T0 = S C,   C = S0^-1 A^-1 T0,
// the source's change from its rest applied to the target's rest as the source would have it: when
// S = S0 the target bone points where the source bone points. C is computed once per bone.
#include "kinema/mocap/retarget.h"

#include <cmath>

#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/ik_two_bone.h"
#include "kinema/skeleton/pose.h"

namespace kinema::mocap {
namespace {

std::vector<glm::mat4> rest_model(const skeleton::Skeleton& s) {
  std::vector<glm::mat4> m(s.joint_count());
  skeleton::local_to_model(s, s.rest_pose(), m);
  return m;
}


// The hips' height above the feet (the lower ankle) at rest; the lowest joint where no foot is mapped.
float hip_height(const skeleton::Skeleton& s, const BoneMap& map, const std::vector<glm::mat4>& m) {
  float floor = 1e30F;
  for (const HumanBone b : {HumanBone::LeftFoot, HumanBone::RightFoot}) {
    if (map[b] >= 0) floor = std::min(floor, skeleton::model_position(m, map[b]).y);
  }
  if (floor == 1e30F) {
    for (std::size_t j = 0; j < s.joint_count(); ++j) floor = std::min(floor, m[j][3].y);
  }
  return skeleton::model_position(m, map[HumanBone::Hips]).y - floor;
}

// The direction of bone b at rest: to the first bone further along that both maps have and that is
// not at the same place.
glm::vec3 rest_direction(HumanBone b, const BoneMap& map, const BoneMap& other, const std::vector<glm::mat4>& m) {
  const glm::vec3 from = skeleton::model_position(m, map[b]);
  for (auto c = child_bone(b); c; c = child_bone(*c)) {
    if (map[*c] < 0 || other[*c] < 0) continue;
    const glm::vec3 d = skeleton::model_position(m, map[*c]) - from;
    if (glm::dot(d, d) > 1e-12F) return d;
  }
  return glm::vec3(0.0F);
}

}  // namespace

Result<Retargeter> Retargeter::build(const skeleton::Skeleton& source, const BoneMap& source_map, const skeleton::Skeleton& target,
                                     const BoneMap& target_map, const RetargetOptions& options) {
  for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
    const char* name = to_string(static_cast<HumanBone>(b));
    if (source_map.joint[b] >= static_cast<int>(source.joint_count())) return fail(std::string("source map: ") + name + ": joint out of range");
    if (target_map.joint[b] >= static_cast<int>(target.joint_count())) return fail(std::string("target map: ") + name + ": joint out of range");
  }
  if (source_map[HumanBone::Hips] < 0) return fail("source map: the hips are not mapped");
  if (target_map[HumanBone::Hips] < 0) return fail("target map: the hips are not mapped");
  Retargeter r;
  r.source_ = &source;
  r.target_ = &target;
  r.options_ = options;
  const std::vector<glm::mat4> sm = rest_model(source), tm = rest_model(target);
  std::vector<glm::quat> s_rest(source.joint_count()), t_rest(target.joint_count());
  for (std::size_t j = 0; j < source.joint_count(); ++j) s_rest[j] = skeleton::model_rotation(sm, static_cast<int>(j));
  for (std::size_t j = 0; j < target.joint_count(); ++j) t_rest[j] = skeleton::model_rotation(tm, static_cast<int>(j));
  r.bone_of_target_.assign(target.joint_count(), -1);
  for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
    const auto bone = static_cast<HumanBone>(b);
    const int s = source_map[bone], t = target_map[bone];
    if (s < 0 || t < 0) continue;
    glm::quat align(1.0F, 0.0F, 0.0F, 0.0F);
    if (options.align_rest) {
      const glm::vec3 ds = rest_direction(bone, source_map, target_map, sm), dt = rest_direction(bone, target_map, source_map, tm);
      if (glm::dot(ds, ds) > 0.0F && glm::dot(dt, dt) > 0.0F) align = skeleton::rotation_between(ds, dt);
    }
    r.bone_of_target_[static_cast<std::size_t>(t)] = static_cast<int>(r.bones_.size());
    r.bones_.push_back(bone);
    r.source_joint_.push_back(s);
    r.target_joint_.push_back(t);
    r.correction_.push_back(glm::normalize(glm::conjugate(s_rest[static_cast<std::size_t>(s)]) * glm::conjugate(align) * t_rest[static_cast<std::size_t>(t)]));
  }
  if (r.bones_.size() < 2) return fail("the maps share fewer than two bones (the hips and one more are needed)");
  r.source_hips_ = source_map[HumanBone::Hips];
  r.target_hips_ = target_map[HumanBone::Hips];
  r.target_hips_rest_ = skeleton::model_position(tm, r.target_hips_);
  const float hs = hip_height(source, source_map, sm), ht = hip_height(target, target_map, tm);
  if (!(hs > 0.0F) || !(ht > 0.0F)) return fail("the hips must stand above the feet in both rest poses (hip heights " + std::to_string(hs) + " and " + std::to_string(ht) + ")");
  r.scale_ = ht / hs;
  const int hp = target.parents()[static_cast<std::size_t>(r.target_hips_)];
  if (hp >= 0) {
    r.target_hips_parent_inverse_ = glm::inverse(tm[static_cast<std::size_t>(hp)]);
  }
  if (options.limb_ik) {
    // The figure's forward at rest (its left hip minus its right, turned a quarter about up), in the
    // hips' frame: knees bend towards it, elbows away, where a straight limb leaves it open.
    glm::vec3 forward(0.0F, 0.0F, 1.0F);
    if (target_map[HumanBone::LeftUpperLeg] >= 0 && target_map[HumanBone::RightUpperLeg] >= 0) {
      const glm::vec3 across = skeleton::model_position(tm, target_map[HumanBone::LeftUpperLeg]) - skeleton::model_position(tm, target_map[HumanBone::RightUpperLeg]);
      const glm::vec3 f = glm::cross(across, glm::vec3(0.0F, 1.0F, 0.0F));
      if (glm::dot(f, f) > 1e-12F) forward = glm::normalize(f);
    }
    const glm::quat hips_rest = t_rest[static_cast<std::size_t>(target_map[HumanBone::Hips])];
    const std::array<HumanBone, 3> limbs[] = {{HumanBone::LeftUpperLeg, HumanBone::LeftLowerLeg, HumanBone::LeftFoot},
                                             {HumanBone::RightUpperLeg, HumanBone::RightLowerLeg, HumanBone::RightFoot},
                                             {HumanBone::LeftUpperArm, HumanBone::LeftLowerArm, HumanBone::LeftHand},
                                             {HumanBone::RightUpperArm, HumanBone::RightLowerArm, HumanBone::RightHand}};
    for (const auto& l : limbs) {
      Limb limb{};
      bool ok = true;
      for (std::size_t k = 0; k < 3; ++k) {
        limb.source[k] = source_map[l[k]];
        limb.target[k] = target_map[l[k]];
        ok = ok && limb.source[k] >= 0 && limb.target[k] >= 0;
      }
      if (!ok || !skeleton::validate_chain(target, skeleton::IkChain(limb.target))) continue;
      const auto length = [](const std::vector<glm::mat4>& m, const std::array<int, 3>& j) {
        return glm::length(skeleton::model_position(m, j[1]) - skeleton::model_position(m, j[0])) + glm::length(skeleton::model_position(m, j[2]) - skeleton::model_position(m, j[1]));
      };
      const float ls = length(sm, limb.source), lt = length(tm, limb.target);
      if (!(ls > 0.0F) || !(lt > 0.0F)) continue;
      limb.ratio = lt / ls;
      limb.length = lt;
      const bool leg = l[0] == HumanBone::LeftUpperLeg || l[0] == HumanBone::RightUpperLeg;
      limb.bend = glm::conjugate(hips_rest) * (leg ? forward : -forward);
      r.limbs_.push_back(limb);
    }
  }
  r.source_world_.resize(source.joint_count());
  // The source joints whose world rotations retarget() reads: the mapped ones (the limbs' among
  // them) and their ancestors, in skeleton order (parents first); not the fingers, End Sites, ...
  std::vector<char> needed(source.joint_count(), 0);
  for (const int j : r.source_joint_) {
    for (int a = j; a >= 0 && needed[static_cast<std::size_t>(a)] == 0; a = source.parents()[static_cast<std::size_t>(a)]) needed[static_cast<std::size_t>(a)] = 1;
  }
  for (std::size_t j = 0; j < needed.size(); ++j) {
    if (needed[j] != 0) r.source_needed_.push_back(static_cast<int>(j));
  }
  r.target_world_.resize(target.joint_count());
  r.target_model_.resize(target.joint_count());
  return r;
}

void Retargeter::retarget(const skeleton::Pose& source_pose, skeleton::Pose& out) const {
  const skeleton::Skeleton& s = *source_;
  const skeleton::Skeleton& t = *target_;
  // The source's world rotations (products along the chain: capture skeletons have no scale), of
  // the joints that are read.
  for (const int i : source_needed_) {
    const auto j = static_cast<std::size_t>(i);
    const int p = s.parents()[j];
    source_world_[j] = p < 0 ? source_pose.rotation[j] : source_world_[static_cast<std::size_t>(p)] * source_pose.rotation[j];
  }
  const skeleton::Pose& rest = t.rest_pose();
  out.translation = rest.translation;
  out.rotation.resize(t.joint_count());
  out.scale = rest.scale;
  for (std::size_t j = 0; j < t.joint_count(); ++j) {
    const int p = t.parents()[j];
    const glm::quat parent = p < 0 ? glm::quat(1.0F, 0.0F, 0.0F, 0.0F) : target_world_[static_cast<std::size_t>(p)];
    const int b = bone_of_target_[j];
    if (b < 0) {
      out.rotation[j] = rest.rotation[j];
      target_world_[j] = parent * rest.rotation[j];
      continue;
    }
    const auto k = static_cast<std::size_t>(b);
    target_world_[j] = glm::normalize(source_world_[static_cast<std::size_t>(source_joint_[k])] * correction_[k]);
    out.rotation[j] = glm::conjugate(parent) * target_world_[j];  // unit to rounding: both are
  }
  // The hips: the source's height (and path) above the ground, scaled. The source hips' model
  // position is its chain's translations, each turned by its parent's world rotation.
  glm::vec3 hips = source_pose.translation[static_cast<std::size_t>(source_hips_)];
  for (int a = s.parents()[static_cast<std::size_t>(source_hips_)]; a >= 0; a = s.parents()[static_cast<std::size_t>(a)]) {
    hips = source_pose.translation[static_cast<std::size_t>(a)] + source_pose.rotation[static_cast<std::size_t>(a)] * hips;
  }
  glm::vec3 world = hips * scale_;
  if (!options_.root_motion) world = glm::vec3(target_hips_rest_.x, world.y, target_hips_rest_.z);
  out.translation[static_cast<std::size_t>(target_hips_)] = glm::vec3(target_hips_parent_inverse_ * glm::vec4(world, 1.0F));
  if (limbs_.empty()) return;
  // Each hand and foot where the capture's is about its shoulder or hip, in limb lengths. The
  // source's end and root positions from its world rotations: the root's offset to the end is the
  // chain's translations turned by their parents' world rotations.
  skeleton::local_to_model(t, out, target_model_);
  for (const Limb& l : limbs_) {
    glm::vec3 from_root(0.0F);
    for (int j = l.source[2]; j != l.source[0] && j >= 0; j = s.parents()[static_cast<std::size_t>(j)]) {
      from_root += source_world_[static_cast<std::size_t>(s.parents()[static_cast<std::size_t>(j)])] * source_pose.translation[static_cast<std::size_t>(j)];
    }
    const glm::vec3 reach = from_root * l.ratio;
    const glm::vec3 root = skeleton::model_position(target_model_, l.target[0]);
    skeleton::TwoBoneSettings settings;
    // The way the rotations bend it, or where a straight limb's middle joint points.
    const glm::vec3 end = skeleton::model_position(target_model_, l.target[2]), axis = end - root;
    const glm::vec3 mid = skeleton::model_position(target_model_, l.target[1]) - root;
    const float along = glm::dot(axis, axis) > 0.0F ? glm::dot(mid, axis) / glm::dot(axis, axis) : 0.0F;
    const glm::vec3 off = mid - along * axis;
    settings.pole = glm::length(off) > 1e-3F * l.length ? off : target_world_[static_cast<std::size_t>(target_hips_)] * l.bend;
    // Already there (the same proportions): nothing to correct, and no twist of a straight limb
    // about its own axis for the solver to choose.
    if (glm::length(end - (root + reach)) <= 1e-5F * l.length) continue;
    const skeleton::IkGoal goal(root + reach, target_world_[static_cast<std::size_t>(l.target[2])]);
    (void)skeleton::solve_two_bone(t, skeleton::IkChain(l.target), goal, settings, out, target_model_);
  }
}

Result<anim::RawClip> Retargeter::retarget_clip(const anim::Clip& source_clip, double frame_time) const {
  if (!(frame_time > 0.0) || !std::isfinite(frame_time)) return fail("retarget_clip: the frame time must be above 0 seconds");
  const double duration = std::max(0.0, source_clip.duration());
  const double frames_needed = std::floor(duration / frame_time + 1e-6) + 1.0;
  if (frames_needed > 1e7) return fail("retarget_clip: more than 10 million frames");
  const auto frames = static_cast<std::size_t>(frames_needed);
  skeleton::ClipSampler sampler(*source_, source_clip);
  skeleton::Pose source_pose, target_pose;
  anim::RawClip clip;
  clip.name = source_clip.name();
  clip.duration = duration;
  const skeleton::Skeleton& t = *target_;
  const auto target_of = [&](std::size_t j, const char* property) {
    return anim::Target{t.names()[j], t.node_index()[j] >= 0 ? t.node_index()[j] : -1, property};
  };
  std::vector<std::size_t> turned;  // the target joints with a rotation channel
  for (std::size_t j = 0; j < t.joint_count(); ++j) {
    if (bone_of_target_[j] >= 0) turned.push_back(j);
  }
  std::vector<anim::RawChannel> rotation(turned.size());
  for (std::size_t k = 0; k < turned.size(); ++k) {
    rotation[k].target = target_of(turned[k], "rotation");
    rotation[k].track.type = anim::ValueType::Rotation;
    rotation[k].track.keys.resize(frames);
  }
  anim::RawChannel translation;
  translation.target = target_of(static_cast<std::size_t>(target_hips_), "translation");
  translation.track.type = anim::ValueType::Vec3;
  translation.track.keys.resize(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    const double time = std::min(static_cast<double>(f) * frame_time, duration);
    sampler.sample(time, source_pose);
    retarget(source_pose, target_pose);
    for (std::size_t k = 0; k < turned.size(); ++k) {
      const glm::quat& q = target_pose.rotation[turned[k]];
      anim::RawKey& key = rotation[k].track.keys[f];
      key.time = time;
      key.value = {q.x, q.y, q.z, q.w};
    }
    const glm::vec3& p = target_pose.translation[static_cast<std::size_t>(target_hips_)];
    anim::RawKey& key = translation.track.keys[f];
    key.time = time;
    key.value = {p.x, p.y, p.z};
  }
  clip.channels.push_back(std::move(translation));
  for (auto& c : rotation) clip.channels.push_back(std::move(c));
  return clip;
}

}  // namespace kinema::mocap
