// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Retargeting: a source skeleton's motion (a capture) played by a target skeleton (a character)
// through two bone maps, the way MotionBuilder and Unity's humanoid retargeting do it: each mapped
// bone's world rotation change from its rest pose is carried over, after a per-bone correction that
// brings the source's rest direction onto the target's (so a capture in a T-pose drives a character
// bound in an A-pose, arms out where the capture's arms are out), and the hips' translation is scaled
// by the ratio of the hip heights. Unmapped target joints keep their rest rotations.
//
// Both skeletons are taken to stand on y = 0 facing the same way in their rest poses (glTF's and
// BVH's +y up; CMU's figures and RiggedFigure face +z).
#include <array>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kinema/anim/clip.h"
#include "kinema/core/result.h"
#include "kinema/mocap/bone_map.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::mocap {

struct RetargetOptions {
  bool root_motion = true;  ///< The hips travel as the source's do (scaled); false: they stay over the rest spot.
  bool align_rest = true;   ///< Correct each bone's rest direction onto the target's (off: the rest poses are alike).
  /// Then place each hand and foot where the capture's is about its shoulder or hip, in units of
  /// the limb's length, by two-bone IK (the skeleton module's) bending the way the rotations bent it
  /// and keeping the hand's or foot's rotation: limbs of other proportions (a longer forearm) keep
  /// the capture's reach and contacts. Limbs whose upper, lower and end joints are not parent and
  /// child in the target are left to the rotations.
  bool limb_ik = true;
};

/// Built once for a pair of skeletons and maps; then each source pose becomes a target pose with
/// no allocation.
class Retargeter {
 public:
  /// Needs the hips and at least one other bone mapped in both maps, and maps that belong to the
  /// skeletons ("target map: leftFoot: joint 40 out of range").
  static Result<Retargeter> build(const skeleton::Skeleton& source, const BoneMap& source_map, const skeleton::Skeleton& target,
                                  const BoneMap& target_map, const RetargetOptions& options = {});

  /// The target pose for one source pose (the target pose is resized to the target skeleton).
  void retarget(const skeleton::Pose& source_pose, skeleton::Pose& target_pose) const;

  /// The source clip sampled every `frame_time` seconds over its duration and retargeted, as an
  /// editable clip for the target skeleton (targets by joint name and the joint's node index, so
  /// that glTF export puts it on the character's nodes): rotations for the mapped joints (the others
  /// keep their rest pose) and the hips' translation.
  Result<anim::RawClip> retarget_clip(const anim::Clip& source_clip, double frame_time) const;

  /// The ratio of the target's hip height to the source's (both above their feet at rest).
  [[nodiscard]] float scale() const noexcept { return scale_; }
  /// The skeletons it was built for (which must outlive it).
  [[nodiscard]] const skeleton::Skeleton& source() const noexcept { return *source_; }
  [[nodiscard]] const skeleton::Skeleton& target() const noexcept { return *target_; }
  /// The bones both maps have.
  [[nodiscard]] std::span<const HumanBone> bones() const noexcept { return bones_; }

 private:
  const skeleton::Skeleton* source_ = nullptr;
  const skeleton::Skeleton* target_ = nullptr;
  RetargetOptions options_;
  std::vector<HumanBone> bones_;
  std::vector<int> source_joint_;           // per bone in bones_
  std::vector<int> source_needed_;          // the source joints whose world rotations are read, parents first
  std::vector<int> target_joint_;
  std::vector<glm::quat> correction_;       // per bone: inverse(source rest world) * inverse(alignment) * target rest world, see retarget.cpp
  std::vector<int> bone_of_target_;         // per target joint: index into bones_, or -1
  int source_hips_ = -1, target_hips_ = -1;
  glm::vec3 target_hips_rest_{0.0F};
  glm::mat4 target_hips_parent_inverse_{1.0F};  // the hips' parent's rest model matrix, inverted
  float scale_ = 1.0F;
  struct Limb {
    std::array<int, 3> source, target;  // upper, lower, end joints
    float ratio;                        // the target limb's length over the source's, at rest
    float length;                       // the target limb's, at rest
    glm::vec3 bend;                     // where the middle joint points when the limb is nearly straight, in the hips' frame
  };
  std::vector<Limb> limbs_;  // the ones two-bone IK places
  // Scratch for retarget() (mutable: a Retargeter serves one thread at a time).
  mutable std::vector<glm::quat> source_world_, target_world_;
  mutable std::vector<glm::mat4> target_model_;
};

}  // namespace kinema::mocap
