// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Inverse kinematics: what every solver shares. A chain is a run of skeleton joints from a root to
// an end effector, each the parent of the next, with an optional limit per joint (joint_limit.h); a
// solver turns the chain's joints (local rotations of the pose) so that the effector reaches a goal
// given in model space (a position, and optionally the effector's orientation), never leaves a limit,
// and reports truthfully whether it reached, after how many iterations, and how far it stayed
// (measured on the final pose).
// Each solver lives in its own file, named after its source: ik_ccd_wang1991.h,
// ik_fabrik_aristidou2011.h, ik_jacobian_transpose_wolovich1984.h, ik_dls_wampler1986.h,
// ik_sdls_buss2005.h, ik_two_bone.h, ik_aim.h.
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kinema/core/result.h"
#include "kinema/skeleton/joint_limit.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::skeleton {

/// Stopping rules of the iterative solvers.
struct IkSettings {
  float tolerance = 1e-3F;          ///< Metres: the effector this close to its goal position has reached it.
  float angular_tolerance = 1e-3F;  ///< Radians, for goals with an orientation.
  int max_iterations = 100;         ///< Sweeps over the chain (or Jacobian steps) at most.
  float damping = 0.05F;            ///< Damped least squares: lambda as a fraction of the chain's reach.
};

/// What a solve did, measured on the final pose. `error` is the largest distance of an effector from
/// its goal position, `angular_error` the largest angle between an effector's orientation and its goal
/// orientation (0 when no goal has one), and `reached` is exactly error <= tolerance and
/// angular_error <= angular_tolerance.
struct IkResult {
  bool reached = false;
  int iterations = 0;  ///< Sweeps or steps (0 when the chain was already there or was laid out straight).
  float error = 0.0F;  ///< Metres.
  float angular_error = 0.0F;  ///< Radians.
};

/// A chain: joints root to effector, and either no limits or one per joint. Views: the caller keeps
/// the arrays.
struct IkChain {
  std::span<const int> joints;
  std::span<const JointLimit> limits;
  IkChain() = default;
  explicit IkChain(std::span<const int> j, std::span<const JointLimit> l = {}) noexcept : joints(j), limits(l) {}
  const JointLimit* limit(std::size_t k) const noexcept { return limits.empty() ? nullptr : &limits[k]; }
};

/// Where an effector should be: a model-space position and, optionally, the model-space rotation its
/// joint should have.
struct IkGoal {
  glm::vec3 position{0.0F};
  std::optional<glm::quat> orientation;
  IkGoal() = default;
  IkGoal(const glm::vec3& p) : position(p) {}  // NOLINT(google-explicit-constructor): a position is a goal
  IkGoal(const glm::vec3& p, const glm::quat& q) : position(p), orientation(q) {}
};

/// One of several effectors solved together (the Jacobian solvers): chains may share joints (a tree),
/// and weights trade one effector's error against another's where not all can be met.
struct IkEffector {
  IkChain chain;
  IkGoal goal;
  float weight = 1.0F;
};

/// Measures several effectors at once: the largest error and angular error, and reached for all.
void measure(std::span<const IkEffector> effectors, std::span<const glm::mat4> model, const IkSettings& settings, IkResult& result) noexcept;

/// Checks that the chain is a run of at least two joints of `skeleton`, each the parent of the next,
/// with no limits or one valid limit per joint (the error names chain[k] or limits[k].field).
Status validate_chain(const Skeleton& skeleton, const IkChain& chain);

/// The shortest rotation taking direction `from` to direction `to` (neither need be unit length;
/// opposite directions turn about any axis perpendicular to them).
glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to) noexcept;

/// The model rotation of joint `joint` (its model matrix without scale).
glm::quat model_rotation(std::span<const glm::mat4> model, int joint) noexcept;

/// The model position of joint `joint` (its model matrix's translation).
inline glm::vec3 model_position(std::span<const glm::mat4> model, int joint) noexcept {
  return glm::vec3(model[static_cast<std::size_t>(joint)][3]);
}

/// The local rotation of joint `joint` (now `local`, under a parent whose model rotation is
/// `parent_rotation`) after a model-space `turn` about its origin, less the limit's stiffness and
/// clamped to the limit (when given): what every solver's turn of a joint comes down to.
glm::quat turned_local(const Skeleton& skeleton, int joint, const glm::quat& parent_rotation, const glm::quat& local, const glm::quat& turn,
                       const JointLimit* limit) noexcept;

/// Turns joint `joint` of the pose by the model-space rotation `turn` about its own origin, less its
/// limit's stiffness and clamped to the limit (when given), then brings the model matrices of its
/// subtree up to date. The parent's model matrix must be current.
void rotate_in_model_space(const Skeleton& skeleton, int joint, const glm::quat& turn, Pose& pose, std::span<glm::mat4> model,
                           const JointLimit* limit = nullptr) noexcept;

/// Gives the chain's effector joint the goal's orientation, as near as its limit allows (nothing
/// when the goal has none). The position solvers (CCD, FABRIK, two-bone) end with it: the effector's
/// own rotation does not move its origin.
void orient_effector(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, Pose& pose, std::span<glm::mat4> model) noexcept;

/// Measures the effector of `chain` against `goal` on `model` into result.error, angular_error and
/// reached.
void measure(const IkChain& chain, const IkGoal& goal, std::span<const glm::mat4> model, const IkSettings& settings,
             IkResult& result) noexcept;
/// The same with the effector's model rotation given (a solver that knows it need not decompose
/// its matrix).
void measure(const IkChain& chain, const IkGoal& goal, std::span<const glm::mat4> model, const glm::quat& effector_rotation,
             const IkSettings& settings, IkResult& result) noexcept;

/// The best pose an iterative solver has seen, where limits keep its iterations from improving every
/// time: the local rotations of its joints at the lowest error offered, and how many offers have
/// gone by since the last improvement (for the solvers' stall rule).
class BestPose {
 public:
  /// Starts from the current rotations of `joints` (in ascending order, as chains and the Jacobian's
  /// joints are; the caller keeps the array) and their error.
  BestPose(std::span<const int> joints, const Pose& pose, float error);
  /// Keeps the pose when `error` is below the best so far, else counts a stall.
  void offer(const Pose& pose, float error);
  [[nodiscard]] int stalled() const noexcept { return stalled_; }
  /// Puts the best pose back, with the model matrices of the joints' subtrees, when its error is
  /// below `error` (the current pose's).
  void restore_if_better(float error, const Skeleton& skeleton, Pose& pose, std::span<glm::mat4> model) const noexcept;

 private:
  void save(const Pose& pose);
  std::span<const int> joints_;
  std::vector<glm::quat> saved_;
  float error_;
  int stalled_ = 0;
};

}  // namespace kinema::skeleton
