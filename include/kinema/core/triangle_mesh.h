// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Triangle meshes for colliders, emitters and obstacles: an indexed list of triangles in float
// precision (the particles' precision), read from Wavefront OBJ or PLY, and a uniform grid over the
// triangles that answers "the first triangle this segment crosses" for swept collision tests.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/core/result.h"

namespace kinema {

/// The total area of indexed triangles, m^2 (in double precision).
[[nodiscard]] double triangles_area(std::span<const glm::vec3> positions, std::span<const std::array<std::uint32_t, 3>> triangles) noexcept;

/// An indexed triangle mesh; metres, in the space of whatever holds it (world space for colliders).
struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< Indices into positions.

  /// Coordinates are limited to +-kMaxCoordinate metres (1e9: a million kilometres).
  static constexpr float kMaxCoordinate = 1.0e9F;

  /// Checks that every index is in range and every position finite and within kMaxCoordinate;
  /// errors name the vertex or the triangle.
  [[nodiscard]] Status validate() const;
  /// The total area, m^2.
  [[nodiscard]] double area() const noexcept;
  /// The same mesh moved by offset and scaled by scale about the origin first.
  [[nodiscard]] TriangleMesh transformed(const glm::vec3& offset, float scale) const;
};

/// Reads OBJ text: `v x y z` and `f a b c ...` lines (polygons split into a fan; `a/t/n` forms and
/// negative, relative indices allowed; other statements ignored). Errors name `name:line`.
Result<TriangleMesh> obj_from_text(std::string_view text, const std::string& name = "obj");
/// Reads an OBJ file; errors name the file and line.
Result<TriangleMesh> read_obj_file(const std::string& path);
/// Reads PLY (ascii or binary): the vertex element's x, y, z and the face element's vertex_indices
/// (polygons split into a fan); other elements and properties skipped. Errors name `name:line` in
/// the header and the element and its index in the body.
Result<TriangleMesh> ply_from_bytes(std::string_view bytes, const std::string& name = "ply");
Result<TriangleMesh> read_ply_file(const std::string& path);
/// The vertex element's x, y, z of a PLY file (a point cloud, such as the frames `kinema run` writes;
/// faces, if any, are read and dropped). Errors as ply_from_bytes's.
Result<std::vector<glm::vec3>> ply_points_from_bytes(std::string_view bytes, const std::string& name = "ply");
Result<std::vector<glm::vec3>> read_ply_points_file(const std::string& path);
/// An .obj or .ply file, by its extension.
Result<TriangleMesh> read_mesh_file(const std::string& path);

/// Uniform random points on a mesh's surface, by area (for emitters). Built once from a mesh.
class SurfaceSampler {
 public:
  /// The sampler for a valid mesh with a positive area; fails otherwise.
  static Result<SurfaceSampler> build(const TriangleMesh& mesh);
  /// The point for three uniform numbers in [0, 1), and the unit normal of its triangle.
  void sample(float r0, float r1, float r2, glm::vec3& point, glm::vec3& normal) const noexcept;

 private:
  std::vector<glm::vec3> a_, ab_, ac_;  // per triangle: a corner and its two edges
  std::vector<double> cumulative_;      // running area, normalised to end at 1
};

/// A uniform grid over a mesh's triangles: each cell lists the triangles whose bounding boxes touch
/// it. Queries visit only the cells a segment's bounding box covers, so their cost grows with the
/// segment, not with the mesh.
class TriangleGrid {
 public:
  /// Where and how a segment first crosses the mesh.
  struct Hit {
    float t = 0.0F;            ///< Fraction of the segment, [0, 1].
    glm::vec3 normal{0.0F};    ///< The triangle's unit normal, facing the segment's start.
    std::uint32_t triangle = 0;
  };

  /// The grid for a valid mesh; cell = 0 picks about two mean triangle edges per cell.
  static Result<TriangleGrid> build(TriangleMesh mesh, float cell = 0.0F);

  /// The earliest crossing of the segment p0 -> p1 with any triangle (both sides count), if any.
  [[nodiscard]] std::optional<Hit> first_hit(const glm::vec3& p0, const glm::vec3& p1) const noexcept;

  [[nodiscard]] const TriangleMesh& mesh() const noexcept { return mesh_; }
  [[nodiscard]] float cell_size() const noexcept { return cell_; }

 private:
  TriangleMesh mesh_;
  glm::vec3 origin_{0.0F};
  glm::ivec3 dims_{1};
  float cell_ = 1.0F;
  std::vector<std::uint32_t> cell_start_;  // CSR: triangles of cell c are items_[cell_start_[c] .. cell_start_[c + 1])
  std::vector<std::uint32_t> items_;
};

/// The crossing of segment p0 -> p1 with triangle (a, b, c) (Moller and Trumbore 1997, both sides):
/// the fraction t in [0, 1] along the segment, or nothing.
std::optional<float> segment_triangle(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& a, const glm::vec3& b,
                                      const glm::vec3& c) noexcept;

}  // namespace kinema
