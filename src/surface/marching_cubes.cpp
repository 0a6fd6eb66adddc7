// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/surface/marching_cubes.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "block_mesher.h"
#include "kinema/core/assert.h"
#include "kinema/core/task.h"
#include "kinema/core/triangle_mesh.h"
#include "particles/vectorise.h"

namespace kinema::surface {

namespace {

int edge_of(int a, int b) {
  for (int e = 0; e < 12; ++e) {
    const auto& c = kEdgeCorners[static_cast<std::size_t>(e)];
    if ((c[0] == a && c[1] == b) || (c[0] == b && c[1] == a)) return e;
  }
  KINEMA_ASSERT(false, "corners a and b share no edge");
  return -1;
}

// Whether two edges of the cube lie on one face (the cube across that face has both edges too).
bool share_face(int e0, int e1) {
  const auto& a = kEdgeCorners[static_cast<std::size_t>(e0)];
  const auto& b = kEdgeCorners[static_cast<std::size_t>(e1)];
  const unsigned all = a[0] & a[1] & b[0] & b[1], none = ~(a[0] | a[1] | b[0] | b[1]) & 7U;
  return (all | none) != 0;
}

// Splits a loop into triangles (keeping its winding) without a diagonal between two edges of one
// face: the cube across that face could draw the same diagonal, and the mesh edge would then have
// four triangles. Found by dynamic programming over the loop's diagonals (a loop has at most 12).
void triangulate(const std::vector<int>& loop, CubeCase& out) {
  const int n = static_cast<int>(loop.size());
  const auto ok = [&](int i, int j) { return j == i + 1 || (i == 0 && j == n - 1) || !share_face(loop[static_cast<std::size_t>(i)], loop[static_cast<std::size_t>(j)]); };
  std::array<std::array<int, 12>, 12> split{};  // the apex k of (i, j)'s triangle; -1 if none works
  for (int len = 2; len < n; ++len) {
    for (int i = 0; i + len < n; ++i) {
      const int j = i + len;
      split[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = -1;
      for (int k = i + 1; k < j; ++k) {
        const bool left = k == i + 1 || split[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] >= 0;
        const bool right = j == k + 1 || split[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] >= 0;
        if (ok(i, k) && ok(k, j) && left && right) {
          split[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = k;
          break;
        }
      }
    }
  }
  const auto emit = [&](int i, int j, int k) {
    KINEMA_ASSERT(out.triangle_count < out.triangles.size(), "a case has at most 8 triangles");
    out.triangles[out.triangle_count++] = {static_cast<std::uint8_t>(loop[static_cast<std::size_t>(i)]), static_cast<std::uint8_t>(loop[static_cast<std::size_t>(k)]),
                                           static_cast<std::uint8_t>(loop[static_cast<std::size_t>(j)])};
  };
  if (split[0][static_cast<std::size_t>(n - 1)] < 0) {  // (not met by any case; the tests check)
    for (int k = 1; k + 1 < n; ++k) emit(0, k + 1, k);
    return;
  }
  std::vector<std::pair<int, int>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    const int k = split[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    emit(i, j, k);
    if (k > i + 1) todo.emplace_back(i, k);
    if (j > k + 1) todo.emplace_back(k, j);
  }
}

// One case: pair the crossing edges face by face, chain the pairs into loops, orient each loop so
// that its normal (at the edges' midpoints) points from the inside corners to the outside ones, and
// fan it into triangles.
CubeCase build_case(unsigned inside) {
  const auto in = [&](int c) { return ((inside >> static_cast<unsigned>(c)) & 1U) != 0; };
  std::array<std::array<int, 2>, 12> link{};
  for (auto& l : link) l = {-1, -1};
  const auto connect = [&](int e0, int e1) {
    for (const auto& [a, b] : {std::pair{e0, e1}, std::pair{e1, e0}}) {
      auto& l = link[static_cast<std::size_t>(a)];
      (l[0] < 0 ? l[0] : l[1]) = b;
    }
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int s = side << axis;
      // The face's corners in cyclic order, and the edges from each to the next.
      const std::array<int, 4> corner{s, s | (1 << u), s | (1 << u) | (1 << v), s | (1 << v)};
      std::array<int, 4> edge{};
      int crossings = 0;
      for (int k = 0; k < 4; ++k) {
        const int a = corner[static_cast<std::size_t>(k)], b = corner[static_cast<std::size_t>((k + 1) % 4)];
        edge[static_cast<std::size_t>(k)] = in(a) != in(b) ? edge_of(a, b) : -1;
        crossings += in(a) != in(b) ? 1 : 0;
      }
      if (crossings == 2) {
        int first = -1;
        for (const int e : edge) {
          if (e < 0) continue;
          if (first < 0) {
            first = e;
          } else {
            connect(first, e);
          }
        }
      } else if (crossings == 4) {
        // Ambiguous: each inside corner cut off by the two edges that meet at it.
        for (int k = 0; k < 4; ++k) {
          if (in(corner[static_cast<std::size_t>(k)])) connect(edge[static_cast<std::size_t>((k + 3) % 4)], edge[static_cast<std::size_t>(k)]);
        }
      }
    }
  }
  const auto midpoint = [](int e) {
    const auto& c = kEdgeCorners[static_cast<std::size_t>(e)];
    return 0.5F * glm::vec3(detail::corner_offset(c[0]) + detail::corner_offset(c[1]));
  };
  CubeCase result;
  std::array<bool, 12> done{};
  for (int start = 0; start < 12; ++start) {
    if (done[static_cast<std::size_t>(start)] || link[static_cast<std::size_t>(start)][0] < 0) continue;
    std::vector<int> loop;
    int prev = -1, e = start;
    while (!done[static_cast<std::size_t>(e)]) {
      done[static_cast<std::size_t>(e)] = true;
      loop.push_back(e);
      const auto& l = link[static_cast<std::size_t>(e)];
      KINEMA_ASSERT(l[0] >= 0 && l[1] >= 0, "a crossing edge pairs on both its faces");
      const int next = l[0] != prev ? l[0] : l[1];
      prev = e;
      e = next;
    }
    KINEMA_ASSERT(e == start && loop.size() >= 3, "the pairs close into loops");
    glm::vec3 area(0.0F), outward(0.0F);
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      area += glm::cross(midpoint(loop[k]) - midpoint(loop[0]), midpoint(loop[k + 1]) - midpoint(loop[0]));
    }
    for (const int le : loop) {
      const auto& c = kEdgeCorners[static_cast<std::size_t>(le)];
      const glm::vec3 d = glm::vec3(detail::corner_offset(c[1]) - detail::corner_offset(c[0]));
      outward += in(c[0]) ? d : -d;
    }
    if (glm::dot(area, outward) < 0.0F) std::reverse(loop.begin() + 1, loop.end());
    triangulate(loop, result);
  }
  return result;
}

// One row of nodes: for each block along it, bit 0 if any of its nine nodes (its eight and the next
// block's first) is inside, bit 1 if any is outside; and whether any value is not finite (v - v is NaN
// for an infinity or a NaN). The flags go through a byte row first so that the compares vectorise.
KINEMA_WIDE_CLONES KINEMA_SELECTS_VECTORISE bool row_segments(const float* row, int n, float iso, std::uint8_t* flags,
                                                              std::uint8_t* segments) {
  int bad = 0;
  for (int x = 0; x < n; ++x) {
    flags[x] = row[x] < iso ? 1 : 2;
    bad |= row[x] - row[x] != 0.0F ? 1 : 0;
  }
  int b = 0, x0 = 0;
  for (; x0 + detail::kBlock < n; ++b, x0 += detail::kBlock) {  // eight flags as one word, folded
    std::uint64_t w;
    std::memcpy(&w, flags + x0, sizeof w);
    w |= w >> 32U;
    w |= w >> 16U;
    w |= w >> 8U;
    segments[b] = static_cast<std::uint8_t>((w | flags[x0 + detail::kBlock]) & 3U);
  }
  for (; x0 < n; ++b, x0 += detail::kBlock) {
    std::uint8_t code = 0;
    for (int x = x0; x < n; ++x) code |= flags[x];
    segments[b] = code;
  }
  return bad != 0;
}

}  // namespace

const std::array<CubeCase, 256>& cube_cases() {
  static const std::array<CubeCase, 256> cases = [] {
    std::array<CubeCase, 256> t{};
    for (unsigned c = 0; c < 256; ++c) t[c] = build_case(c);
    return t;
  }();
  return cases;
}

double SurfaceMesh::area() const noexcept { return triangles_area(positions, triangles); }

double SurfaceMesh::volume() const noexcept {
  double sum = 0.0;
  for (const auto& t : triangles) {
    const glm::dvec3 a(positions[t[0]]), b(positions[t[1]]), c(positions[t[2]]);
    sum += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return sum;
}

void taubin_smooth(SurfaceMesh& mesh, int iterations, float lambda, float mu, TaskSystem* tasks) {
  const std::size_t n = mesh.positions.size();
  if (iterations <= 0 || n == 0) return;
  TaskSystem inline_tasks(1);
  TaskSystem& ts = tasks != nullptr ? *tasks : inline_tasks;
  // Each vertex's neighbours (the other ends of its edges, each once), as compressed rows.
  std::vector<std::uint32_t> start(n + 1, 0), adjacent;
  {
    std::vector<std::uint64_t> edges;
    edges.reserve(mesh.triangles.size() * 6);
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
        edges.push_back(a << 32U | b);
        edges.push_back(b << 32U | a);
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    adjacent.resize(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e) {
      ++start[(edges[e] >> 32U) + 1];
      adjacent[e] = static_cast<std::uint32_t>(edges[e]);
    }
    for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  }
  std::vector<glm::vec3> next(n);
  const auto step = [&](float factor) {
    ts.parallel_for(n, 1024, [&](std::size_t begin, std::size_t end) {
      for (std::size_t v = begin; v < end; ++v) {
        const std::uint32_t a = start[v], b = start[v + 1];
        if (a == b) {
          next[v] = mesh.positions[v];
          continue;
        }
        glm::vec3 mean(0.0F);
        for (std::uint32_t k = a; k < b; ++k) mean += mesh.positions[adjacent[k]];
        mean /= static_cast<float>(b - a);
        next[v] = mesh.positions[v] + factor * (mean - mesh.positions[v]);
      }
    });
    mesh.positions.swap(next);
  };
  for (int i = 0; i < iterations; ++i) {
    step(lambda);
    step(mu);
  }
  // Normals from the moved triangles (summed in triangle order: the same on any thread count).
  std::vector<glm::vec3> normals(n, glm::vec3(0.0F));
  for (const auto& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const glm::vec3 area = glm::cross(b - a, c - a);  // twice the area, along the normal
    for (const auto v : t) normals[v] += area;
  }
  for (std::size_t v = 0; v < n; ++v) {
    const float len = glm::length(normals[v]);
    if (len > 0.0F) mesh.normals[v] = normals[v] / len;
  }
}

Result<SurfaceMesh> marching_cubes(const ScalarGrid& grid, float iso, TaskSystem* tasks) {
  const glm::ivec3 dims = grid.dims;
  if (dims.x < 2 || dims.y < 2 || dims.z < 2) return fail("marching cubes: the grid needs at least 2 nodes along each axis");
  if (dims.x > (1 << 20) || dims.y > (1 << 20) || dims.z > (1 << 20)) return fail("marching cubes: over 2^20 nodes along an axis");
  const auto count = static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y) * static_cast<std::size_t>(dims.z);
  if (grid.values.size() != count) {
    return fail("marching cubes: " + std::to_string(grid.values.size()) + " values for " + std::to_string(count) + " nodes");
  }
  if (!(grid.spacing > 0.0F) || !std::isfinite(grid.spacing)) return fail("marching cubes: the spacing must be positive");
  if (!std::isfinite(iso)) return fail("marching cubes: the iso value is not finite");
  const auto first_bad_node = [&]() -> Status {
    for (std::size_t i = 0; i < count; ++i) {
      if (std::isfinite(grid.values[i])) continue;
      const std::size_t x = i % static_cast<std::size_t>(dims.x), y = (i / static_cast<std::size_t>(dims.x)) % static_cast<std::size_t>(dims.y),
                        z = i / (static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y));
      return fail("marching cubes: the value at node (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ") is not finite");
    }
    return {};
  };
  (void)cube_cases();  // built before the threads need it
  TaskSystem inline_tasks(1);
  TaskSystem& ts = tasks != nullptr ? *tasks : inline_tasks;
  const glm::ivec3 cells = dims - 1;
  // Every node in a block (the last one may own nothing but the grid's far face), so that each edge has
  // the block of its lower node to hold its vertex.
  const glm::ivec3 nb = (dims + detail::kBlock - 1) / detail::kBlock;
  const auto blocks = static_cast<std::size_t>(nb.x) * static_cast<std::size_t>(nb.y) * static_cast<std::size_t>(nb.z);
  std::vector<detail::BlockMesh> meshes(blocks);
  std::atomic<bool> bad{false};
  // Which rows of which blocks have nodes on both sides (a pass over the values in memory order).
  std::vector<std::uint8_t> segments(static_cast<std::size_t>(nb.x) * static_cast<std::size_t>(dims.y) * static_cast<std::size_t>(dims.z));
  ts.parallel_for(static_cast<std::size_t>(dims.z), 4, [&](std::size_t begin, std::size_t end) {
    std::vector<std::uint8_t> flags(static_cast<std::size_t>(dims.x));
    for (std::size_t z = begin; z < end; ++z) {
      for (std::size_t y = 0; y < static_cast<std::size_t>(dims.y); ++y) {
        const std::size_t r = y + static_cast<std::size_t>(dims.y) * z;
        if (row_segments(&grid.values[r * static_cast<std::size_t>(dims.x)], dims.x, iso, flags.data(), &segments[r * static_cast<std::size_t>(nb.x)])) {
          bad.store(true, std::memory_order_relaxed);
        }
      }
    }
  });
  if (bad.load()) return tl::unexpected(first_bad_node().error());
  ts.parallel_for(blocks, 4, [&](std::size_t begin, std::size_t end) {
    detail::BlockNodes nodes;
    for (std::size_t j = begin; j < end; ++j) {
      const glm::ivec3 bc(static_cast<int>(j % static_cast<std::size_t>(nb.x)), static_cast<int>((j / static_cast<std::size_t>(nb.x)) % static_cast<std::size_t>(nb.y)),
                          static_cast<int>(j / (static_cast<std::size_t>(nb.x) * static_cast<std::size_t>(nb.y))));
      const glm::ivec3 g0 = bc * detail::kBlock;
      nodes.lo = glm::max(glm::ivec3(-1), -g0);
      nodes.hi = glm::min(glm::ivec3(detail::kBlock + 1), dims - 1 - g0);
      nodes.cells = glm::clamp(cells - g0, glm::ivec3(0), glm::ivec3(detail::kBlock));
      // The block's own nodes and the layer above them decide whether anything crosses.
      const glm::ivec3 top = glm::min(glm::ivec3(detail::kBlock), nodes.hi);
      std::uint8_t code = 0;
      for (int z = 0; z <= top.z; ++z) {
        for (int y = 0; y <= top.y; ++y) {
          code |= segments[static_cast<std::size_t>(bc.x) + static_cast<std::size_t>(nb.x) * (static_cast<std::size_t>(g0.y + y) + static_cast<std::size_t>(dims.y) * static_cast<std::size_t>(g0.z + z))];
        }
      }
      if (code != 3) continue;
      const bool interior = glm::all(glm::greaterThanEqual(g0, glm::ivec3(1))) && glm::all(glm::lessThanEqual(g0 + (detail::kBlock + 1), dims - 1));
      for (int z = -1; z <= detail::kBlock + 1; ++z) {
        const int gz = std::clamp(g0.z + z, 0, dims.z - 1);
        for (int y = -1; y <= detail::kBlock + 1; ++y) {
          const int gy = std::clamp(g0.y + y, 0, dims.y - 1);
          const float* row = &grid.values[static_cast<std::size_t>(dims.x) * (static_cast<std::size_t>(gy) + static_cast<std::size_t>(dims.y) * static_cast<std::size_t>(gz))];
          float* out = &nodes.v[static_cast<std::size_t>(detail::BlockNodes::index(-1, y, z))];
          if (interior) {
            std::memcpy(out, row + (g0.x - 1), sizeof(float) * detail::kRim);
          } else {
            for (int x = -1; x <= detail::kBlock + 1; ++x) out[x + 1] = row[std::clamp(g0.x + x, 0, dims.x - 1)];
          }
        }
      }
      detail::mesh_block(nodes, iso, grid.origin + grid.spacing * glm::vec3(g0), grid.spacing, meshes[j]);
    }
  });
  const auto neighbour = [&](std::size_t j, glm::ivec3 d) -> std::int64_t {
    return static_cast<std::int64_t>(j) + d.x + static_cast<std::int64_t>(nb.x) * (d.y + static_cast<std::int64_t>(nb.y) * d.z);
  };
  return detail::assemble(meshes, neighbour, ts);
}

}  // namespace kinema::surface
