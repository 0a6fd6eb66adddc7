// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Skeletons: an editable RawSkeleton (joint names, parents, rest transforms) validated once and built
// into an immutable Skeleton (ozz-animation's RawSkeleton and Skeleton): joints in depth-first order,
// so that every parent comes before its children and a joint's descendants follow it in one run;
// parent indices; the rest pose as a Pose (structure of arrays).
//
// Runtime transforms are float32, as in glTF, three.js and ozz-animation.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kinema/core/result.h"

namespace kinema::skeleton {

/// A joint's transform relative to its parent (local space): translation in metres, a unit
/// rotation quaternion, scale factors. The matrix is T * R * S, as in glTF and three.js.
struct JointTransform {
  glm::vec3 translation{0.0F};
  glm::quat rotation{1.0F, 0.0F, 0.0F, 0.0F};  ///< GLM's (w, x, y, z) constructor order: identity.
  glm::vec3 scale{1.0F};
};

/// A pose: every joint's local transform, one array per component (structure of arrays), indexed
/// like the skeleton's joints.
struct Pose {
  std::vector<glm::vec3> translation;  ///< Local, metres.
  std::vector<glm::quat> rotation;     ///< Local, unit quaternions.
  std::vector<glm::vec3> scale;        ///< Local scale factors.

  [[nodiscard]] std::size_t size() const noexcept { return rotation.size(); }
  /// Joint i's transform.
  [[nodiscard]] JointTransform joint(std::size_t i) const noexcept { return {translation[i], rotation[i], scale[i]}; }
  void set(std::size_t i, const JointTransform& t) noexcept {
    translation[i] = t.translation;
    rotation[i] = t.rotation;
    scale[i] = t.scale;
  }
  void resize(std::size_t n) {
    translation.resize(n, glm::vec3(0.0F));
    rotation.resize(n, glm::quat(1.0F, 0.0F, 0.0F, 0.0F));
    scale.resize(n, glm::vec3(1.0F));
  }
};

/// One editable joint.
struct RawJoint {
  std::string name;     ///< May be empty (glTF nodes need no name); non-empty names must be unique.
  int parent = -1;      ///< Index into RawSkeleton::joints, -1 for a root.
  JointTransform rest;  ///< The rest (bind) pose, local to the parent.
  int node_index = -1;  ///< Index of the node in the source file (glTF), -1 when there is none.
};

/// An editable skeleton: joints in any order, each naming its parent by index.
struct RawSkeleton {
  std::vector<RawJoint> joints;
};

/// An immutable skeleton: at most 65 535 joints, depth-first.
class Skeleton {
 public:
  /// Validates and builds. Errors name the joint ("joints[4] (hand_L): parent 9 is out of range (the
  /// skeleton has 6 joints)"): a parent out of range, a cycle, a duplicate name, a non-finite or
  /// zero-length rotation, a non-finite translation or scale. Rotations are normalised.
  static Result<Skeleton> build(const RawSkeleton& raw);

  [[nodiscard]] std::size_t joint_count() const noexcept { return parents_.size(); }
  /// Parent of each joint (-1 for roots); parents()[i] < i.
  [[nodiscard]] std::span<const int> parents() const noexcept { return parents_; }
  [[nodiscard]] std::span<const std::string> names() const noexcept { return names_; }
  /// Joint i's descendants are the joints i + 1 .. subtree_end(i) - 1.
  [[nodiscard]] int subtree_end(std::size_t i) const noexcept { return subtree_end_[i]; }
  /// For each joint, its index in the RawSkeleton it was built from.
  [[nodiscard]] std::span<const int> raw_index() const noexcept { return raw_index_; }
  /// For each joint, its source file's node index (RawJoint::node_index).
  [[nodiscard]] std::span<const int> node_index() const noexcept { return node_index_; }
  /// The rest pose.
  [[nodiscard]] const Pose& rest_pose() const noexcept { return rest_; }
  /// The joint with that (non-empty) name, or -1.
  [[nodiscard]] int find(std::string_view name) const noexcept;
  /// The joint built from that source file node, or -1.
  [[nodiscard]] int find_node(int node_index) const noexcept;

  Skeleton() = default;

 private:
  std::vector<std::string> names_;
  std::vector<int> parents_;
  std::vector<int> subtree_end_;
  std::vector<int> raw_index_;
  std::vector<int> node_index_;
  Pose rest_;
};

}  // namespace kinema::skeleton
