// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The marching-cubes engine behind both front ends (a dense ScalarGrid, and the sparse blocks of a
// particle field): the lattice is cut into blocks of kBlock^3 cells, each block meshed on its own
// from a local copy of its nodes and a rim around them (one node below, two above: its cells reach
// one node up, the central differences one more either side). A vertex belongs to the block that
// holds its edge's lower node, so a block's cells find their vertices in their own block or in the
// seven above it; vertices are numbered block by block in a fixed order, whatever the thread count.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/core/task.h"
#include "kinema/surface/marching_cubes.h"

namespace kinema::surface::detail {

inline constexpr int kBlock = 8;
inline constexpr int kRim = kBlock + 3;  // local node coordinates -1 .. kBlock + 1
inline constexpr int kRimNodes = kRim * kRim * kRim;
inline constexpr int kOwnedEdges = kBlock * kBlock * kBlock * 3;
inline constexpr std::uint16_t kNoVertex = 0xFFFF;

/// A block's nodes and rim, local coordinates -1 .. kBlock + 1 on each axis; `lo` and `hi` are the
/// range of local coordinates that exist (a dense grid's faces cut it short), `cells` how many of
/// the block's cells exist along each axis.
struct BlockNodes {
  std::array<float, kRimNodes> v;
  glm::ivec3 lo{-1}, hi{kBlock + 1};
  glm::ivec3 cells{kBlock};
  [[nodiscard]] static int index(int x, int y, int z) noexcept { return (x + 1) + kRim * ((y + 1) + kRim * (z + 1)); }
  [[nodiscard]] float at(int x, int y, int z) const noexcept { return v[static_cast<std::size_t>(index(x, y, z))]; }
};

/// One block's share of the mesh, with local vertex numbers; its cells' triangles refer to vertices
/// as (block offset 0..7, local number) until the final numbering is known.
struct BlockMesh {
  std::vector<std::uint16_t> edge_vertex;  // kOwnedEdges entries, or empty when the block has no vertex
  std::vector<glm::vec3> positions, normals;
  struct Cell {
    std::uint16_t cell;  // x + kBlock (y + kBlock z)
    std::uint8_t cube_case;
  };
  std::vector<Cell> cells;
};

/// Corner c's offset.
[[nodiscard]] inline glm::ivec3 corner_offset(int c) noexcept { return {c & 1, (c >> 1) & 1, (c >> 2) & 1}; }

/// The gradient of the local field at a node, central differences inside, one-sided at lo / hi.
[[nodiscard]] inline glm::vec3 node_gradient(const BlockNodes& b, glm::ivec3 n, float inv_spacing) noexcept {
  glm::vec3 g;
  for (int a = 0; a < 3; ++a) {
    glm::ivec3 m0 = n, m1 = n;
    m0[a] = std::max(n[a] - 1, b.lo[a]);
    m1[a] = std::min(n[a] + 1, b.hi[a]);
    const float d = b.at(m1.x, m1.y, m1.z) - b.at(m0.x, m0.y, m0.z);
    g[a] = m1[a] > m0[a] ? d * inv_spacing / static_cast<float>(m1[a] - m0[a]) : 0.0F;
  }
  return g;
}

/// Meshes one block's nodes: its vertices (edges with a lower node in the block whose ends straddle
/// iso) and its cells with a non-empty case. `base` is node (0, 0, 0) of the block, in metres.
inline void mesh_block(const BlockNodes& b, float iso, const glm::vec3& base, float spacing, BlockMesh& out) {
  out.positions.clear();
  out.normals.clear();
  out.cells.clear();
  out.edge_vertex.assign(kOwnedEdges, kNoVertex);
  const float inv_spacing = 1.0F / spacing;
  // Each rim row's inside nodes as bits (bit k: local x = k - 1), once: the rows' masks give every
  // cell's case, every crossing edge and every row that can be skipped.
  std::array<std::uint16_t, kRim * kRim> mask;
  for (int r = 0; r < kRim * kRim; ++r) {
    unsigned m = 0;
    for (int k = 0; k < kRim; ++k) m |= (b.v[static_cast<std::size_t>(r * kRim + k)] < iso ? 1U : 0U) << static_cast<unsigned>(k);
    mask[static_cast<std::size_t>(r)] = static_cast<std::uint16_t>(m);
  }
  // The mask of local row (y, z), shifted so that bit x is local x.
  const auto row_mask = [&](int y, int z) -> unsigned { return mask[static_cast<std::size_t>((y + 1) + kRim * (z + 1))] >> 1U; };
  constexpr unsigned kOwned = (1U << kBlock) - 1;  // x = 0 .. kBlock - 1
  // The vertices of one row of owned nodes (fixed y and z), x by x and each x along x, y, z: the lower
  // node in the block and the upper one within the grid.
  const auto row_vertices = [&](int y, int z) {
    const unsigned m = row_mask(y, z);
    const unsigned owned = kOwned & ((2U << static_cast<unsigned>(std::min(b.hi.x, kBlock))) - 1U);
    std::array<unsigned, 3> crossing{
        (m ^ (m >> 1U)) & owned & ((1U << static_cast<unsigned>(std::max(b.hi.x, 0))) - 1U),  // x + 1 <= hi.x
        y + 1 <= b.hi.y ? (m ^ row_mask(y + 1, z)) & owned : 0U,
        z + 1 <= b.hi.z ? (m ^ row_mask(y, z + 1)) & owned : 0U};
    for (unsigned any = crossing[0] | crossing[1] | crossing[2]; any != 0; any &= any - 1U) {
      const int x = std::countr_zero(any);
      for (int a = 0; a < 3; ++a) {
        if (((crossing[static_cast<std::size_t>(a)] >> static_cast<unsigned>(x)) & 1U) == 0) continue;
        glm::ivec3 m1(x, y, z);
        ++m1[a];
        const float f0 = b.at(x, y, z), f1 = b.at(m1.x, m1.y, m1.z);
        const float t = (iso - f0) / (f1 - f0);
        glm::vec3 p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
        p[a] += t;
        const glm::vec3 g = glm::mix(node_gradient(b, {x, y, z}, inv_spacing), node_gradient(b, m1, inv_spacing), t);
        const float len = glm::length(g);
        out.edge_vertex[static_cast<std::size_t>((x + kBlock * (y + kBlock * z)) * 3 + a)] = static_cast<std::uint16_t>(out.positions.size());
        out.positions.push_back(base + spacing * p);
        out.normals.push_back(len > 0.0F ? g / len : glm::vec3(0.0F, 1.0F, 0.0F));
      }
    }
  };
  // A row of cells (fixed y and z), from the masks of its four node rows (corner c = x | 2y | 4z);
  // nothing when those rows are all on one side (then the row of owned nodes has no crossing edge
  // either, and with_vertices skips it too).
  const auto row_cells = [&](int y, int z, bool with_vertices) {
    const unsigned full = (2U << static_cast<unsigned>(b.cells.x)) - 1U;  // nodes 0 .. cells.x
    const unsigned m00 = row_mask(y, z) & full, m10 = row_mask(y + 1, z) & full, m01 = row_mask(y, z + 1) & full,
                   m11 = row_mask(y + 1, z + 1) & full;
    if ((m00 | m10 | m01 | m11) == 0 || (m00 & m10 & m01 & m11) == full) return;
    if (with_vertices) row_vertices(y, z);
    for (int x = 0; x < b.cells.x; ++x) {
      const auto u = static_cast<unsigned>(x);
      const unsigned cube = ((m00 >> u) & 3U) | (((m10 >> u) & 3U) << 2U) | (((m01 >> u) & 3U) << 4U) | (((m11 >> u) & 3U) << 6U);
      if (cube == 0 || cube == 255) continue;
      out.cells.push_back({static_cast<std::uint16_t>(x + kBlock * (y + kBlock * z)), static_cast<std::uint8_t>(cube)});
    }
  };
  if (b.cells == glm::ivec3(kBlock)) {
    // A whole block (all its cells, so its owned nodes' upper neighbours exist): a row of cells that
    // is all on one side owns no crossing edge either, and both are skipped together.
    for (int z = 0; z < kBlock; ++z) {
      for (int y = 0; y < kBlock; ++y) row_cells(y, z, true);
    }
  } else {
    // At a grid's far faces: owned nodes without cells (the faces' own edges) are visited too.
    for (int z = 0; z < kBlock && z <= b.hi.z; ++z) {
      for (int y = 0; y < kBlock && y <= b.hi.y; ++y) row_vertices(y, z);
    }
    for (int z = 0; z < b.cells.z; ++z) {
      for (int y = 0; y < b.cells.y; ++y) row_cells(y, z, false);
    }
  }
  if (out.positions.empty()) out.edge_vertex.clear();
}

/// Numbers every block's vertices and writes the mesh. neighbour(job, d) is the job index of the
/// block at offset d (each component 0 or 1) from the job's block (job itself for d = 0); a cell's
/// edge always has its vertex in one of those.
template <class Neighbour>
SurfaceMesh assemble(const std::vector<BlockMesh>& blocks, const Neighbour& neighbour, TaskSystem& tasks) {
  const std::size_t n = blocks.size();
  std::vector<std::uint32_t> first_vertex(n + 1, 0), first_triangle(n + 1, 0);
  const auto& cases = cube_cases();
  for (std::size_t j = 0; j < n; ++j) {
    first_vertex[j + 1] = first_vertex[j] + static_cast<std::uint32_t>(blocks[j].positions.size());
    std::uint32_t t = 0;
    for (const auto& cell : blocks[j].cells) t += cases[cell.cube_case].triangle_count;
    first_triangle[j + 1] = first_triangle[j] + t;
  }
  SurfaceMesh mesh;
  mesh.positions.resize(first_vertex[n]);
  mesh.normals.resize(first_vertex[n]);
  mesh.triangles.resize(first_triangle[n]);
  tasks.parallel_for(n, 8, [&](std::size_t begin, std::size_t end) {
    for (std::size_t j = begin; j < end; ++j) {
      const BlockMesh& b = blocks[j];
      std::copy(b.positions.begin(), b.positions.end(), mesh.positions.begin() + first_vertex[j]);
      std::copy(b.normals.begin(), b.normals.end(), mesh.normals.begin() + first_vertex[j]);
      std::array<std::int64_t, 8> around{};
      for (int d = 0; d < 8; ++d) around[static_cast<std::size_t>(d)] = neighbour(j, corner_offset(d));
      std::size_t t = first_triangle[j];
      for (const auto& cell : b.cells) {
        const glm::ivec3 c(cell.cell % kBlock, (cell.cell / kBlock) % kBlock, cell.cell / (kBlock * kBlock));
        const CubeCase& cc = cases[cell.cube_case];
        for (int k = 0; k < cc.triangle_count; ++k) {
          auto& tri = mesh.triangles[t++];
          for (int v = 0; v < 3; ++v) {
            const int e = cc.triangles[static_cast<std::size_t>(k)][static_cast<std::size_t>(v)];
            const glm::ivec3 m = c + corner_offset(kEdgeCorners[static_cast<std::size_t>(e)][0]);
            const glm::ivec3 d(m.x >= kBlock, m.y >= kBlock, m.z >= kBlock);
            const glm::ivec3 local = m - kBlock * d;
            const auto owner = static_cast<std::size_t>(around[static_cast<std::size_t>(d.x | (d.y << 1) | (d.z << 2))]);
            const std::uint16_t lv = blocks[owner].edge_vertex[static_cast<std::size_t>(
                (local.x + kBlock * (local.y + kBlock * local.z)) * 3 + e / 4)];
            tri[static_cast<std::size_t>(v)] = first_vertex[owner] + lv;
          }
        }
      }
    }
  });
  return mesh;
}

}  // namespace kinema::surface::detail
