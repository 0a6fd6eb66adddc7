// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Solving a captured performance into blend-shape weights: markers (or detected landmarks) on the
// actor's face, frame by frame, to the weights of the actor's shapes that put the face's landmark
// vertices where the markers are.
//   1. The head's rigid motion comes off first: the rotation and translation that best carry the
//      neutral face's stable landmarks (the nose bridge, the eye corners: parts expressions barely
//      move) onto their markers, by Horn's closed form (1987, "Closed-form solution of absolute
//      orientation using unit quaternions": the eigenvector of the largest eigenvalue of a 4 x 4
//      symmetric matrix), and its inverse is applied to every marker.
//   2. Then the weights w minimise |B w - d|^2 + tikhonov |w|^2 + smoothness |w - w_prev|^2 with every
//      weight in [0, 1], where d is each present landmark's displacement from the neutral and B the
//      shapes' displacements there (bounded least squares, by projected coordinate descent on the
//      normal equations: a strictly convex problem, so it converges to its one minimum).
//   3. Mutually exclusive pairs (jawLeft / jawRight, eyeLookIn_L / eyeLookOut_L, ...) are one
//      signed variable: at most one of the two is ever non-zero.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kinema/core/result.h"
#include "kinema/morph/blend_shapes.h"
#include "kinema/morph/markers.h"

namespace kinema::morph {

/// Named landmark vertices of a face: marker `names[i]` sits on vertex `vertices[i]`.
struct Landmarks {
  std::vector<std::string> names;
  std::vector<std::uint32_t> vertices;
};

/// The ICT face's 68 landmarks (ICTFace.json's landmark_vertices, the usual 68-point layout), named
/// "landmark00" to "landmark67".
Landmarks ict_landmarks(std::span<const std::uint32_t> vertices);

struct SolveSettings {
  float tikhonov = 1e-7F;    ///< Per shape, in square metres (a weight of 1 costs as much as this much squared residual).
  float smoothness = 0.0F;   ///< Towards the previous frame's weights, in square metres.
  int max_sweeps = 500;      ///< Coordinate-descent sweeps per frame.
  float tolerance = 1e-7F;   ///< Stop when no weight moves more than this in a sweep.
  /// Landmarks (indices into Landmarks) that expressions barely move, for the rigid alignment; empty:
  /// no alignment (the markers are in the face's frame).
  std::vector<int> stable;
  /// Mutually exclusive shapes (indices into the BlendShapeSet): each pair one signed variable.
  std::vector<std::pair<int, int>> exclusive;
};

/// ICT's stable landmarks in the 68-point layout: the nose bridge (27 to 30) and the eyes' inner and
/// outer corners (36, 39, 42, 45).
std::vector<int> ict_stable_landmarks();
/// Left/right and in/out pairs of a face named as ICT's is (jawLeft/jawRight, mouthLeft/mouthRight,
/// eyeLookIn_L/eyeLookOut_L, eyeLookUp_L/eyeLookDown_L, the same for _R), those it has.
std::vector<std::pair<int, int>> ict_exclusive_pairs(const BlendShapeSet& shapes);

struct FrameSolve {
  std::vector<float> weights;   ///< One per shape, in [0, 1].
  float rms = 0.0F;             ///< The fitted landmarks' distance from their markers, RMS (metres).
  int sweeps = 0;
  glm::quat head_rotation{1.0F, 0.0F, 0.0F, 0.0F};  ///< The rigid motion taken off (face to capture).
  glm::vec3 head_translation{0.0F};
};

class FaceSolver {
 public:
  /// Errors: a landmark vertex out of range, a stable landmark or exclusive shape out of range, a
  /// corrective in an exclusive pair, fewer than three stable landmarks.
  static Result<FaceSolver> build(const BlendShapeSet& shapes, const Landmarks& landmarks, const SolveSettings& settings = {});

  /// One frame: the landmarks' marker positions (one per landmark, in the Landmarks' order) and which
  /// are present; `previous`: the last frame's weights (empty: none, no smoothness). Errors: fewer
  /// than three stable landmarks present.
  Result<FrameSolve> solve_frame(std::span<const glm::vec3> markers, std::span<const std::uint8_t> present, std::span<const float> previous) const;

  /// A whole track, its markers matched to the landmarks by name; each frame starts from the last.
  /// Errors name the marker the face has no landmark for.
  Result<std::vector<FrameSolve>> solve(const MarkerTrack& track) const;

  /// The shapes whose landmark displacements are all below 1e-5 m: the markers cannot see them, so
  /// their weights solve to 0.
  [[nodiscard]] std::vector<int> unobservable() const;

  FaceSolver() = default;

 private:
  const BlendShapeSet* shapes_ = nullptr;
  Landmarks landmarks_;
  SolveSettings settings_;
  std::vector<glm::vec3> neutral_;          // per landmark
  std::vector<glm::vec3> displacement_;     // landmark x shape: shape j's displacement at landmark i ([i * S + j])
  std::vector<int> partner_;                // per shape: its exclusive partner, or -1
  std::vector<double> gram_;                // B^T B over every landmark (shapes x shapes)
  int solve_weights(const std::vector<double>& g, const std::vector<double>& b, std::vector<double>& w) const;
};

/// The landmarks' positions on a face evaluated at `weights` (for tests and for making performances).
std::vector<glm::vec3> landmark_positions(const BlendShapeSet& shapes, const Landmarks& landmarks, std::span<const float> weights);

}  // namespace kinema::morph
