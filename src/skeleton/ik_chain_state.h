// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The position solvers' working copy of a chain (internal): each chain joint's model position and
// rotation and its local rotation, so that a turn of one joint updates the joints after it by
// quaternion products along the chain alone, instead of decomposing matrices and recomputing the
// whole subtree's model matrices after every turn. store() writes the local rotations back into the
// pose and brings the model matrices up to date once.
//
// The offsets from joint to joint are measured once in each joint's rotated frame, so scale on the
// chain is kept as long as it is uniform (a non-uniform scale above a turning joint would shear, which
// decompose() cannot represent either).
#include <array>
#include <cmath>
#include <new>
#include <span>
#include <vector>

#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton::detail {

class ChainState {
 public:
  /// Reads the chain's joints from `pose` and `model` (which must be current).
  ChainState(const Skeleton& skeleton, const IkChain& chain, const Pose& pose, std::span<const glm::mat4> model)
      : skeleton_(skeleton), chain_(chain), n_(chain.joints.size()) {
    if (n_ > kInline) {
      heap_p_.resize(3 * n_);
      heap_q_.resize(2 * n_);
    }
    p_ = n_ > kInline ? heap_p_.data() : inline_p_.data();
    o_ = p_ + n_;
    f_ = o_ + n_;
    r_ = n_ > kInline ? heap_q_.data() : inline_q_.data();
    local_ = r_ + n_;
    // One decomposition (the chain's parent); the chain's rotations are products of its locals.
    const int parent = skeleton.parents()[static_cast<std::size_t>(chain.joints[0])];
    parent_ = parent < 0 ? glm::quat(1.0F, 0.0F, 0.0F, 0.0F) : model_rotation(model, parent);
    // The locals normalised first, each on its own (their square roots overlap), so that the chain of
    // products from joint to joint waits on no square root.
    for (std::size_t i = 0; i < n_; ++i) local_[i] = glm::normalize(pose.rotation[static_cast<std::size_t>(chain.joints[i])]);
    for (std::size_t i = 0; i < n_; ++i) {
      const auto j = static_cast<std::size_t>(chain.joints[i]);
      p_[i] = glm::vec3(model[j][3]);
      r_[i] = parent_rotation(i) * local_[i];
      if (i > 0) o_[i] = glm::conjugate(r_[i - 1]) * (p_[i] - p_[i - 1]);
    }
  }

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  [[nodiscard]] const glm::vec3& position(std::size_t i) const noexcept { return p_[i]; }
  [[nodiscard]] const glm::quat& rotation(std::size_t i) const noexcept { return r_[i]; }
  [[nodiscard]] const glm::quat& local(std::size_t i) const noexcept { return local_[i]; }
  [[nodiscard]] const glm::vec3& effector() const noexcept { return p_[n_ - 1]; }
  /// The model rotation of joint i's parent.
  [[nodiscard]] glm::quat parent_rotation(std::size_t i) const noexcept { return i == 0 ? parent_ : r_[i - 1]; }
  /// Joint i's bone (to joint i + 1) in model space.
  [[nodiscard]] glm::vec3 bone(std::size_t i) const noexcept { return r_[i] * o_[i + 1]; }

  /// Turns joint i by the model-space rotation `turn` about its origin (less its limit's stiffness,
  /// clamped to its limit), and moves the joints after it.
  void turn(std::size_t i, const glm::quat& turn) noexcept {
    set_local(i, local_after(i, turn));
    follow(i);
  }

  /// Turns joint i by `turn` ignoring its limit and stiffness (two-bone IK applies them at the end),
  /// and moves the joints after it.
  void turn_free(std::size_t i, const glm::quat& turn) noexcept {
    r_[i] = glm::normalize(turn * r_[i]);
    local_[i] = glm::conjugate(parent_rotation(i)) * r_[i];
    follow(i);
  }

  /// turn_free() without renormalising joint i's rotation: for a solver that turns each joint only
  /// once or twice (two-bone), where the norm drifts by rounding alone and store() normalises the
  /// local rotations it writes; an iterative solver's thousands of turns need turn_free().
  void turn_free_once(std::size_t i, const glm::quat& turn) noexcept {
    r_[i] = turn * r_[i];
    local_[i] = glm::conjugate(parent_rotation(i)) * r_[i];
    follow(i);
  }

  /// Turns joint i as turn() does but moves only `point` (a position moved by joint i, the effector)
  /// with it: the joints after i keep stale positions and rotations until follow(). CCD's sweep from
  /// the tip to the root needs nothing else, since a turn never moves the joints before it.
  void turn_carrying(std::size_t i, const glm::quat& turn, glm::vec3& point) noexcept {
    const JointLimit* limit = chain_.limit(i);
    if (limit == nullptr || (limit->kind == JointLimit::Kind::Free && !(limit->stiffness > 0.0F))) {
      // Free: the model rotation turns by `turn` itself, and the local one follows from it (two
      // quaternion products instead of four).
      r_[i] = glm::normalize(turn * r_[i]);
      local_[i] = glm::conjugate(parent_rotation(i)) * r_[i];
      point = p_[i] + turn * (point - p_[i]);
      return;
    }
    const glm::quat before = r_[i];
    set_local(i, local_after(i, turn));
    point = p_[i] + (r_[i] * glm::conjugate(before)) * (point - p_[i]);
  }

  /// CCD's turn of joint i: the shortest rotation pointing `point` (the effector) at `target` about
  /// joint i's origin, with the effector moved along. On a free joint the turned effector is placed
  /// straight onto the line towards the target at its old distance (which is where the rotation puts
  /// it), sharing the rotation's square root: the chain of dependent operations from one turn to the
  /// next is what a CCD sweep's time is.
  void aim_carrying(std::size_t i, const glm::vec3& target, glm::vec3& point) noexcept {
    const JointLimit* limit = chain_.limit(i);
    const glm::vec3 from = point - p_[i], to = target - p_[i];
    const float a2 = glm::dot(from, from), b2 = glm::dot(to, to);
    const float ab = std::sqrt(a2 * b2);
    const float d = glm::dot(from, to);
    if (!(ab > 0.0F) || d < -0.999999F * ab || (limit != nullptr && (limit->kind != JointLimit::Kind::Free || limit->stiffness > 0.0F))) {
      turn_carrying(i, rotation_between(from, to), point);
      return;
    }
    const glm::vec3 c = glm::cross(from, to);
    const glm::quat turn = glm::normalize(glm::quat(ab + d, c.x, c.y, c.z));  // as rotation_between()
    r_[i] = glm::normalize(turn * r_[i]);
    local_[i] = glm::conjugate(parent_rotation(i)) * r_[i];
    point = p_[i] + to * (ab / b2);  // |from| / |to| = ab / b2
  }

  /// The local rotation turning joint i by `turn` would give it (stiffness and limit applied).
  [[nodiscard]] glm::quat local_after(std::size_t i, const glm::quat& turn) const noexcept;

  /// Gives the last joint the model rotation `goal`, as near as its limit and stiffness allow (what
  /// orient_effector does), from the chain's own rotations: no matrix decomposed, and store() then
  /// brings the subtree up to date once.
  void orient_end(const glm::quat& goal) noexcept {
    const std::size_t e = n_ - 1;
    set_local(e, local_after(e, glm::normalize(goal * glm::conjugate(r_[e]))));
  }

  /// Sets joint i's local rotation without moving the joints after it (follow() does).
  void set_local(std::size_t i, const glm::quat& local) noexcept {
    local_[i] = local;
    r_[i] = glm::normalize(parent_rotation(i) * local);
  }
  /// The joints after joint i, by their offsets, from joint i's rotation.
  void follow(std::size_t i) noexcept {
    for (std::size_t k = i + 1; k < n_; ++k) {
      p_[k] = p_[k - 1] + r_[k - 1] * o_[k];
      // Unit to float rounding: every turned joint's rotation is normalised, and so are the locals in
      // store(); within a solve the norms drift by a few ulps, not more.
      r_[k] = r_[k - 1] * local_[k];
    }
  }

  /// Turns every joint, root first, by the shortest rotation that points its bone at wanted[i + 1]
  /// (FABRIK's positions back to rotations, on a chain without limits): one pass, each joint's
  /// rotation from its parent's new one, so that each keeps its twist.
  void point_bones(const glm::vec3* wanted) noexcept {
    for (std::size_t i = 0; i + 1 < n_; ++i) {
      if (i > 0) {
        p_[i] = p_[i - 1] + r_[i - 1] * o_[i];
        r_[i] = glm::normalize(r_[i - 1] * local_[i]);
      }
      const glm::quat turn = rotation_between(r_[i] * o_[i + 1], wanted[i + 1] - p_[i]);
      r_[i] = glm::normalize(turn * r_[i]);
      local_[i] = glm::conjugate(parent_rotation(i)) * r_[i];
    }
    follow(n_ - 2);
  }

  /// The chain's local rotations into the pose, and the model matrices of its subtree.
  void store(Pose& pose, std::span<glm::mat4> model) const noexcept {
    for (std::size_t i = 0; i < n_; ++i) pose.rotation[static_cast<std::size_t>(chain_.joints[i])] = glm::normalize(local_[i]);
    local_to_model(skeleton_, pose, chain_.joints[0], model);
  }

 private:
  static constexpr std::size_t kInline = 32;
  // Storage for chains up to kInline joints that is not zeroed on construction (GLM's constructors
  // zero every vector and quaternion, which for 32 joints costs more than a two-bone solve).
  template <class T, std::size_t N>
  struct Uninitialised {
    alignas(T) unsigned char bytes[sizeof(T) * N];
    T* data() noexcept { return std::launder(reinterpret_cast<T*>(bytes)); }
  };
  const Skeleton& skeleton_;
  const IkChain& chain_;
  std::size_t n_;
  glm::quat parent_{1.0F, 0.0F, 0.0F, 0.0F};
  Uninitialised<glm::vec3, 3 * kInline> inline_p_;
  Uninitialised<glm::quat, 2 * kInline> inline_q_;
  std::vector<glm::vec3> heap_p_;
  std::vector<glm::quat> heap_q_;
  glm::vec3* p_ = nullptr;  // positions
  glm::vec3* o_ = nullptr;  // o_[i]: joint i's offset from joint i - 1, in joint i - 1's rotated frame
  glm::vec3* f_ = nullptr;  // spare (FABRIK's positions)
  glm::quat* r_ = nullptr;  // model rotations
  glm::quat* local_ = nullptr;

 public:
  /// Scratch positions, one per joint (FABRIK's targets for each joint).
  [[nodiscard]] glm::vec3* scratch() noexcept { return f_; }
};

inline glm::quat ChainState::local_after(std::size_t i, const glm::quat& turn) const noexcept {
  return turned_local(skeleton_, chain_.joints[i], parent_rotation(i), local_[i], turn, chain_.limit(i));
}

}  // namespace kinema::skeleton::detail
