// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Isosurfaces by marching cubes (Lorensen and Cline 1987): a scalar field sampled on a lattice of
// nodes becomes a welded, watertight, consistently oriented triangle mesh of the level set
// {f = iso}. Inside is f < iso (a signed distance's convention: negative inside), so a triangle's
// counter-clockwise side and its vertices' normals face where f grows, out of the surface.
//
// The 256-case table is generated from the cube's faces rather than typed in: on each face the
// crossing edges are paired (on an ambiguous face, two inside corners diagonally across, each inside
// corner is cut off on its own), the pairs chain into closed loops and each loop is split into
// triangles with no diagonal between two edges of one face (the cube across that face could draw the
// same diagonal). A face's pairing depends on its four corners alone, so the two cubes that share a
// face agree on it and the mesh has no cracks. See docs/surface.md.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/core/result.h"

namespace kinema {
class TaskSystem;
}

namespace kinema::surface {

/// A triangle mesh with a normal per vertex; metres, in the space of the field that made it.
struct SurfaceMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  ///< Unit, one per position, facing out of the surface.
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< Counter-clockwise seen from outside.

  /// The total area, m^2.
  [[nodiscard]] double area() const noexcept;
  /// The volume enclosed (divergence theorem; positive for a closed, outward-facing mesh), m^3.
  [[nodiscard]] double volume() const noexcept;
};

/// A scalar field on a box lattice of nodes: node (i, j, k) sits at origin + spacing (i, j, k) and its
/// value is values[i + dims.x (j + dims.y k)].
struct ScalarGrid {
  glm::ivec3 dims{0};      ///< Nodes along x, y and z; each >= 2.
  glm::vec3 origin{0.0F};  ///< Node (0, 0, 0), metres.
  float spacing = 1.0F;    ///< Between neighbouring nodes, metres; > 0.
  std::vector<float> values;

  [[nodiscard]] float at(int i, int j, int k) const noexcept {
    return values[static_cast<std::size_t>(i) +
                  static_cast<std::size_t>(dims.x) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims.y) * k)];
  }
};

/// One case of the marching-cubes table: the triangles of a cube whose inside corners are the set
/// bits of the case's index (corner c at (c & 1, c >> 1 & 1, c >> 2 & 1)), as triples of edge numbers.
/// Edge e joins corner kEdgeCorners[e][0] to kEdgeCorners[e][1], along axis e / 4.
struct CubeCase {
  std::uint8_t triangle_count = 0;
  std::array<std::array<std::uint8_t, 3>, 8> triangles{};
};
inline constexpr std::array<std::array<std::uint8_t, 2>, 12> kEdgeCorners{{
    {0, 1}, {2, 3}, {4, 5}, {6, 7},  // along x
    {0, 2}, {1, 3}, {4, 6}, {5, 7},  // along y
    {0, 4}, {1, 5}, {2, 6}, {3, 7},  // along z
}};
/// The 256 cases, built on first use.
[[nodiscard]] const std::array<CubeCase, 256>& cube_cases();

/// Taubin's smoothing (Taubin 1995, "A signal processing approach to fair surface design"): each
/// iteration moves every vertex lambda of the way to the mean of its neighbours, then back by mu
/// (negative) of the way, which smooths bumps without the shrinking of plain Laplacian smoothing; the
/// normals are then the area-weighted normals of the triangles around each vertex. The triangles do
/// not change (the mesh stays closed and oriented). iterations >= 0; lambda in (0, 1), mu < -lambda.
void taubin_smooth(SurfaceMesh& mesh, int iterations, float lambda = 0.5F, float mu = -0.53F, TaskSystem* tasks = nullptr);

/// The mesh of {f = iso} over a grid: a vertex on every lattice edge the level set crosses (shared by
/// the cubes around that edge), at the linear interpolation of the edge's two values; its normal is
/// the field's gradient there (central differences at the edge's nodes, one-sided at the grid's faces,
/// interpolated). Fails on a malformed grid (dims, value count, spacing) or a value that is not
/// finite, naming the node. The same mesh, vertex for vertex, for any thread count.
Result<SurfaceMesh> marching_cubes(const ScalarGrid& grid, float iso, TaskSystem* tasks = nullptr);

}  // namespace kinema::surface
