// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Skinning: a mesh's bind-pose vertices bent by a skeleton's joints. A RawSkin (vertices, their
// joint influences, the inverse bind matrices) is validated once and built into a Skin whose
// influences are normalised and laid out for the vertex loops; each frame the joints' model
// matrices become skinning matrices (model * inverse bind), and the vertices are skinned by linear
// blending or by dual quaternions (Kavan et al. 2007), positions and normals, on a task system's
// threads when one is given.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/core/result.h"
#include "kinema/core/task.h"

namespace kinema::skeleton {

/// An editable skin.
struct RawSkin {
  std::vector<int> joints;               ///< Skin joint -> skeleton joint.
  std::vector<glm::mat4> inverse_bind;   ///< Per skin joint: model space to the joint's bind space.
  std::vector<glm::vec3> positions;      ///< Bind pose, model space, metres.
  std::vector<glm::vec3> normals;        ///< Empty or one per vertex.
  int influences = 0;                    ///< Influences per vertex (>= 1).
  std::vector<std::uint32_t> vertex_joints;  ///< vertices x influences: skin joint indices.
  std::vector<float> vertex_weights;     ///< vertices x influences: >= 0, finite, not all zero per vertex.
  /// Optional: where each group of four influences came from ("attributes.WEIGHTS_1 (accessor 7)"),
  /// named in errors.
  std::vector<std::string> influence_sources;
};

/// Checks inverse bind matrices: every entry finite, the 3x3 part invertible with room to spare.
/// Errors name the matrix ("inverse bind matrix 3: not invertible (determinant 0)"). Skin::build
/// calls it; a file's reader calls it once per skin, before the skin's meshes are built.
Status validate_inverse_bind(std::span<const glm::mat4> inverse_bind);

/// An immutable skin. Influences are normalised to sum to 1 per vertex and padded to 4 or 8 (or
/// kept as given above 8) with zero weights on the vertex's first joint.
class Skin {
 public:
  /// Validates and builds; `skeleton_joints` is the skeleton's joint count. Errors name the vertex
  /// and influence: a joint index past the skin's joints, a negative or non-finite weight, weights
  /// all zero; an inverse bind matrix that is not finite or not invertible; a non-finite position.
  static Result<Skin> build(const RawSkin& raw, std::size_t skeleton_joints);

  [[nodiscard]] std::size_t vertex_count() const noexcept { return positions_.size(); }
  [[nodiscard]] std::size_t joint_count() const noexcept { return joints_.size(); }
  /// Influences stored per vertex: 4, 8 or the raw count above 8.
  [[nodiscard]] int influences() const noexcept { return influences_; }
  [[nodiscard]] std::span<const int> joints() const noexcept { return joints_; }
  [[nodiscard]] std::span<const glm::mat4> inverse_bind() const noexcept { return inverse_bind_; }
  [[nodiscard]] std::span<const glm::vec3> bind_positions() const noexcept { return positions_; }
  [[nodiscard]] std::span<const glm::vec3> bind_normals() const noexcept { return normals_; }
  [[nodiscard]] std::span<const std::uint16_t> vertex_joints() const noexcept { return vertex_joints_; }
  [[nodiscard]] std::span<const float> vertex_weights() const noexcept { return vertex_weights_; }

  Skin() = default;

 private:
  std::vector<int> joints_;
  std::vector<glm::mat4> inverse_bind_;
  std::vector<glm::vec3> positions_;
  std::vector<glm::vec3> normals_;
  int influences_ = 4;
  std::vector<std::uint16_t> vertex_joints_;
  std::vector<float> vertex_weights_;
};

/// Skinning matrices: out[j] = model[skin.joints()[j]] * skin.inverse_bind()[j] (joint_count() of them).
void skinning_matrices(const Skin& skin, std::span<const glm::mat4> model, std::span<glm::mat4> out) noexcept;

/// How vertices follow their joints.
enum class SkinningMethod : std::uint8_t {
  LinearBlend,                 ///< The weighted sum of the skinning matrices (three.js, glTF).
  DualQuaternionKavan2007,     ///< Kavan, Collins, Zara and O'Sullivan 2007, "Skinning with dual
                               ///< quaternions": no candy-wrapper collapse under twist. Joints with
                               ///< scale take the paper's two-phase fallback: each matrix split into
                               ///< a rigid part and a stretch (polar decomposition), the stretches
                               ///< blended linearly, then the rigid parts as dual quaternions.
};

/// Skins every vertex: positions (x, y, z per vertex, vertex_count() * 3 floats, model space) and,
/// when `normals` is not empty and the skin has normals, unit normals in the same layout.
/// `matrices` are skinning_matrices(). Runs on `tasks`' threads when given.
void skin_vertices(const Skin& skin, SkinningMethod method, std::span<const glm::mat4> matrices, std::span<float> positions,
                   std::span<float> normals = {}, TaskSystem* tasks = nullptr);

}  // namespace kinema::skeleton
