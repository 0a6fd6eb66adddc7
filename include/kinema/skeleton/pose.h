// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// What is done to poses every frame: local to model space (forward kinematics, for the whole
// skeleton or from one joint down, the partial update IK needs), model back to local, and blending.
// Pure functions of their inputs that allocate nothing (ozz-animation's LocalToModelJob and BlendingJob).
#include <span>

#include <glm/glm.hpp>

#include "kinema/skeleton/skeleton.h"

namespace kinema::skeleton {

/// The matrix of a local transform: T * R * S.
glm::mat4 to_matrix(const JointTransform& t) noexcept;

/// Translation, rotation and scale of an affine matrix without shear (a negative determinant puts
/// the reflection in the scale's x).
JointTransform decompose(const glm::mat4& m) noexcept;

/// Forward kinematics: model[i] = model[parent(i)] * local(i), roots taking `root` (model to world,
/// identity by default) as their parent. `model` holds joint_count() matrices; `pose` is the skeleton's size.
void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<glm::mat4> model,
                    const glm::mat4& root = glm::mat4(1.0F)) noexcept;

/// The same for joint `from` and its descendants only: model[parent(from)] must be up to date.
void local_to_model(const Skeleton& skeleton, const Pose& pose, int from, std::span<glm::mat4> model,
                    const glm::mat4& root = glm::mat4(1.0F)) noexcept;

/// The same for several joints and their descendants (`from` in ascending order; a joint inside an
/// earlier one's subtree is covered by it): what an IK step that turned several joints needs.
void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<const int> from, std::span<glm::mat4> model,
                    const glm::mat4& root = glm::mat4(1.0F)) noexcept;

/// Inverse kinematics' way back: the local pose whose model matrices are `model` (each joint's
/// parent's inverse times its own), decomposed without shear.
void model_to_local(const Skeleton& skeleton, std::span<const glm::mat4> model, Pose& pose,
                    const glm::mat4& root = glm::mat4(1.0F)) noexcept;

/// One input of blend(): a pose, its weight, and optionally a weight per joint (masks: an upper
/// body layer, say), multiplied with `weight`.
struct BlendLayer {
  const Pose* pose = nullptr;
  float weight = 1.0F;                  ///< >= 0.
  std::span<const float> joint_weights;  ///< Empty, or joint_count() weights >= 0.
};

/// Blends layers joint by joint: translations and scales by weighted mean, rotations by normalised
/// weighted sum (each turned to the first layer's hemisphere). Where a joint's weights sum to less
/// than 1 the rest pose takes the remainder (the anim module's Mixer does the same for its override
/// layers); where they sum to more, they are normalised. `out` is resized to the skeleton.
void blend(const Skeleton& skeleton, std::span<const BlendLayer> layers, Pose& out);

}  // namespace kinema::skeleton
