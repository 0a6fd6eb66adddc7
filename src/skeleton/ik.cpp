// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinema/core/portable_math.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {

Status validate_chain(const Skeleton& skeleton, const IkChain& chain) {
  const auto& joints = chain.joints;
  if (joints.size() < 2) return fail("chain: expected at least two joints, found " + std::to_string(joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i] < 0 || static_cast<std::size_t>(joints[i]) >= skeleton.joint_count()) {
      return fail("chain[" + std::to_string(i) + "]: joint " + std::to_string(joints[i]) + " is out of range (the skeleton has " +
                  std::to_string(skeleton.joint_count()) + ")");
    }
    if (i > 0 && skeleton.parents()[static_cast<std::size_t>(joints[i])] != joints[i - 1]) {
      return fail("chain[" + std::to_string(i) + "]: joint " + std::to_string(joints[i]) + "'s parent is not chain[" + std::to_string(i - 1) +
                  "] (joint " + std::to_string(joints[i - 1]) + ")");
    }
  }
  if (!chain.limits.empty()) {
    if (chain.limits.size() != joints.size()) {
      return fail("limits: expected one per joint (" + std::to_string(joints.size()) + "), found " + std::to_string(chain.limits.size()));
    }
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (auto ok = validate(chain.limits[i]); !ok) return tl::unexpected(ok.error().within("limits[" + std::to_string(i) + "]"));
    }
  }
  return {};
}

glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to) noexcept {
  // The half-way quaternion (|a| |b| + a.b, a x b), normalised: no trigonometry, two square roots.
  const float ab = std::sqrt(glm::dot(from, from) * glm::dot(to, to));
  if (!(ab > 0.0F)) return glm::quat(1.0F, 0.0F, 0.0F, 0.0F);
  const float d = glm::dot(from, to);
  if (d < -0.999999F * ab) {
    // Opposite: half a turn about any perpendicular axis.
    const glm::vec3 a = glm::normalize(from);
    glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), a);
    if (glm::dot(axis, axis) < 1e-6F) axis = glm::cross(glm::vec3(0, 1, 0), a);
    return portable::angle_axis(3.14159265358979F, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(from, to);
  return glm::normalize(glm::quat(ab + d, c.x, c.y, c.z));
}

glm::quat model_rotation(std::span<const glm::mat4> model, int joint) noexcept {
  return decompose(model[static_cast<std::size_t>(joint)]).rotation;
}

glm::quat turned_local(const Skeleton& skeleton, int joint, const glm::quat& parent_rotation, const glm::quat& local, const glm::quat& turn,
                       const JointLimit* limit) noexcept {
  glm::quat t = turn;
  if (limit != nullptr && limit->stiffness > 0.0F) t = portable::slerp(glm::quat(1.0F, 0.0F, 0.0F, 0.0F), turn, 1.0F - limit->stiffness);
  // The turn seen from the parent's frame.
  glm::quat out = glm::normalize(glm::conjugate(parent_rotation) * t * parent_rotation * local);
  if (limit != nullptr) out = clamp_to_limit(*limit, skeleton.rest_pose().rotation[static_cast<std::size_t>(joint)], out);
  return out;
}

void rotate_in_model_space(const Skeleton& skeleton, int joint, const glm::quat& turn, Pose& pose, std::span<glm::mat4> model,
                           const JointLimit* limit) noexcept {
  const auto j = static_cast<std::size_t>(joint);
  const int p = skeleton.parents()[j];
  // The parent's model rotation: its matrix without scale.
  const glm::quat parent = p < 0 ? glm::quat(1.0F, 0.0F, 0.0F, 0.0F) : model_rotation(model, p);
  pose.rotation[j] = turned_local(skeleton, joint, parent, pose.rotation[j], turn, limit);
  local_to_model(skeleton, pose, joint, model);
}

void orient_effector(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, Pose& pose, std::span<glm::mat4> model) noexcept {
  if (!goal.orientation) return;
  const int e = chain.joints.back();
  const glm::quat now = model_rotation(model, e);
  rotate_in_model_space(skeleton, e, glm::normalize(*goal.orientation * glm::inverse(now)), pose, model, chain.limit(chain.joints.size() - 1));
}

void measure(std::span<const IkEffector> effectors, std::span<const glm::mat4> model, const IkSettings& settings, IkResult& result) noexcept {
  result.error = 0.0F;
  result.angular_error = 0.0F;
  for (const IkEffector& f : effectors) {
    IkResult one;
    measure(f.chain, f.goal, model, settings, one);
    result.error = std::max(result.error, one.error);
    result.angular_error = std::max(result.angular_error, one.angular_error);
  }
  result.reached = result.error <= settings.tolerance && result.angular_error <= settings.angular_tolerance;
}

void measure(const IkChain& chain, const IkGoal& goal, std::span<const glm::mat4> model, const IkSettings& settings,
             IkResult& result) noexcept {
  const glm::quat rotation = goal.orientation ? model_rotation(model, chain.joints.back()) : glm::quat(1.0F, 0.0F, 0.0F, 0.0F);
  measure(chain, goal, model, rotation, settings, result);
}

void measure(const IkChain& chain, const IkGoal& goal, std::span<const glm::mat4> model, const glm::quat& effector_rotation,
             const IkSettings& settings, IkResult& result) noexcept {
  const auto e = static_cast<std::size_t>(chain.joints.back());
  result.error = glm::length(glm::vec3(model[e][3]) - goal.position);
  result.angular_error = goal.orientation ? angle_between(effector_rotation, *goal.orientation) : 0.0F;
  result.reached = result.error <= settings.tolerance && result.angular_error <= settings.angular_tolerance;
}

BestPose::BestPose(std::span<const int> joints, const Pose& pose, float error) : joints_(joints), error_(error) { save(pose); }

void BestPose::save(const Pose& pose) {
  saved_.clear();
  for (const int j : joints_) saved_.push_back(pose.rotation[static_cast<std::size_t>(j)]);
}

void BestPose::offer(const Pose& pose, float error) {
  if (error < error_) {
    error_ = error;
    save(pose);
    stalled_ = 0;
  } else {
    ++stalled_;
  }
}

void BestPose::restore_if_better(float error, const Skeleton& skeleton, Pose& pose, std::span<glm::mat4> model) const noexcept {
  if (!(error_ < error)) return;
  for (std::size_t k = 0; k < joints_.size(); ++k) pose.rotation[static_cast<std::size_t>(joints_[k])] = saved_[k];
  local_to_model(skeleton, pose, joints_, model);
}

}  // namespace kinema::skeleton
