// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Blend shapes (morph targets): a neutral mesh and, per shape, the displacement of each vertex at
// full weight; a face is neutral + sum of w_j * shape_j (Lewis et al. 2014, "Practice and Theory of
// Blendshape Facial Models", the delta form). Editable RawBlendShapes (from glTF morph targets or
// from code) are validated and built once into an immutable BlendShapeSet that evaluates any
// weights into positions (and normals), allocation-free, on any number of threads.
//   - In-between shapes (Maya's, Lewis et al. section 4.4): a shape may also be reached partway, at
//     weights 0 < t_1 < ... < 1; between two of them (and 0 and 1) the displacement is interpolated
//     linearly, beyond 1 and below 0 the nearest segment is extended.
//   - Corrective shapes (Lewis et al. section 4.5): a shape whose weight is the product of other
//     shapes' weights (jawOpen x mouthSmile_L, say), added to fix what their sum gets wrong.
// Runtime form: the vertices in blocks of 128; per block, each shape that moves a vertex there keeps
// its displacements either densely (all 128 vertices, when at least 20% of them move) or as a sparse
// list of (vertex, displacement). A block is filled from the neutral, then the dense displacements
// are added sixteen floats at a time held in registers across all the shapes (each output value
// loaded and stored once per block, not once per shape), then the sparse ones; the same order in
// every build and on every thread count, so threads split the blocks and give the same bits,
// natively and in wasm. (Block size and threshold measured on the ICT face: docs/benchmarks.md.)
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/anim/gltf.h"
#include "kinema/core/result.h"
#include "kinema/core/task.h"

namespace kinema::morph {

/// A shape reached partway: its displacements at `weight` of the shape's weight.
struct RawInBetween {
  float weight = 0.5F;           ///< In (0, 1), distinct from the shape's other in-betweens.
  std::vector<float> positions;  ///< Displacement, x, y, z per vertex (the mesh's space, metres).
  std::vector<float> normals;    ///< Normal displacement per vertex, or empty (none).
};

struct RawShape {
  std::string name;              ///< Unique and non-empty ("jawOpen").
  std::vector<float> positions;  ///< Displacement at weight 1, x, y, z per vertex.
  std::vector<float> normals;    ///< Normal displacement per vertex, or empty (none).
  std::vector<RawInBetween> in_betweens;  ///< Any order.
  /// Non-empty: a corrective, whose weight is the product of these shapes' weights (each a shape
  /// that is not itself a corrective); the weight given for it is ignored.
  std::vector<int> drivers;
};

struct RawBlendShapes {
  std::vector<float> positions;           ///< The neutral mesh, x, y, z per vertex.
  std::vector<float> normals;             ///< Its normals per vertex, or empty.
  std::vector<std::uint32_t> triangles;   ///< Three vertex indices each, or empty (for recomputed normals).
  std::vector<RawShape> shapes;
};

/// The blend shapes of a glTF primitive with morph targets: its targets in order, named by
/// mesh.extras.targetNames (else "target 0", ...; a repeated name gets " (2)", ...), its
/// triangles when the primitive is a triangle list. `source` names the file in errors.
Result<RawBlendShapes> blend_shapes_from_gltf(const anim::GltfMorphPrimitive& primitive, const std::string& source);

class BlendShapeSet {
 public:
  /// Validates and builds. Errors name the shape and field ("shapes[3] (jawOpen): positions has 9
  /// values for 4 vertices", "... in_betweens[1]: weight 1.2 is not inside (0, 1)", "... drivers[0]:
  /// shape 7 is a corrective itself"): sizes, finite numbers, names, in-between weights, drivers.
  static Result<BlendShapeSet> build(const RawBlendShapes& raw);

  [[nodiscard]] std::size_t vertex_count() const noexcept { return vertex_count_; }
  [[nodiscard]] std::size_t shape_count() const noexcept { return names_.size(); }
  [[nodiscard]] const std::string& name(std::size_t shape) const noexcept { return names_[shape]; }
  /// The shape of that name, or -1.
  [[nodiscard]] int find(std::string_view name) const noexcept;
  [[nodiscard]] bool is_corrective(std::size_t shape) const noexcept { return !drivers_[shape].empty(); }
  /// The neutral mesh, x, y, z per vertex.
  [[nodiscard]] std::span<const float> neutral() const noexcept { return neutral_; }
  [[nodiscard]] std::span<const float> neutral_normals() const noexcept { return neutral_normals_; }
  [[nodiscard]] std::span<const std::uint32_t> triangles() const noexcept { return triangles_; }
  /// Whether any shape displaces normals.
  [[nodiscard]] bool has_normal_displacements() const noexcept { return !normal_deltas_.entries.empty(); }
  /// Stored displacements (vertex-shape pairs, in-betweens included; dense blocks count every slot).
  [[nodiscard]] std::size_t stored_displacements() const noexcept;

  /// The positions for `weights` (one per shape; correctives' are ignored): x, y, z per vertex into
  /// `positions` (3 x vertex_count() floats). With `normals` (3 x vertex_count() floats, or empty for
  /// none): the neutral normals plus the weighted normal displacements, renormalised, when shapes
  /// displace normals; else the area-weighted normals of the triangles around each vertex of the
  /// new positions (recompute_normals), or the neutral normals when there are no triangles.
  void evaluate(std::span<const float> weights, std::span<float> positions, std::span<float> normals = {}, TaskSystem* tasks = nullptr) const noexcept;

  /// Each vertex's normal from `positions`: the sum of its triangles' cross products (area-weighted),
  /// normalised; a vertex in no triangle keeps its neutral normal (or +z).
  void recompute_normals(std::span<const float> positions, std::span<float> normals, TaskSystem* tasks = nullptr) const noexcept;

  /// The weight of each stored displacement set (each shape's in-betweens by weight, then the shape
  /// itself, shape by shape) for these shape weights: the in-betweens' hat functions of the shape's
  /// weight, a corrective's the product of its drivers' weights. What evaluate() multiplies by.
  void displacement_weights(std::span<const float> weights, std::span<float> out) const noexcept;
  [[nodiscard]] std::size_t displacement_sets() const noexcept { return sets_.size(); }

  BlendShapeSet() = default;

  static constexpr std::size_t kBlock = 128;  ///< Vertices per block.

 private:
  // One stored displacement set: a shape's displacements at weight `at` (1 for the shape itself, the
  // in-between's weight for one), reached from `from` and left towards `to` (the neighbouring
  // in-betweens' weights, or 0 and 1). The first set's ramp extends below 0, the last two past 1.
  struct Set {
    std::uint32_t shape;
    float from, at, to;
    bool first, last, before_last;
  };
  struct Entry {
    std::uint32_t set;
    std::uint32_t count;   // 0: dense (kBlock vertices from `offset` in dense, 3 floats each)
    std::uint32_t offset;  // into dense (floats) or sparse (items)
  };
  struct Sparse {
    std::uint32_t vertex;  // within the block
    float d[3];
  };
  // Per block: its entries, in set order.
  struct Deltas {
    std::vector<std::uint32_t> block_begin;  // blocks + 1
    std::vector<Entry> entries;
    std::vector<float> dense;
    std::vector<Sparse> sparse;
  };
  static void add_deltas(const std::vector<std::span<const float>>& per_set, std::size_t vertex_count, Deltas& out);
  void evaluate_block(const Deltas& deltas, std::span<const float> base, std::size_t block, std::span<const float> set_weights,
                      std::span<float> out) const noexcept;

  std::size_t vertex_count_ = 0;
  std::vector<std::string> names_;
  std::vector<std::vector<int>> drivers_;
  std::vector<Set> sets_;
  std::vector<float> neutral_, neutral_normals_;
  std::vector<std::uint32_t> triangles_;
  // Per vertex, its triangles (CSR), for recompute_normals.
  std::vector<std::uint32_t> vertex_triangle_begin_, vertex_triangles_;
  Deltas position_deltas_, normal_deltas_;
};

}  // namespace kinema::morph
