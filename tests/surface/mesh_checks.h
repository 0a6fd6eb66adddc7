// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Topology checks of a triangle mesh for the surface tests: open, overused and misoriented edges, and
// the Euler characteristic V - E + F (2 for a sphere, 0 for a torus).
#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>

#include "kinema/surface/marching_cubes.h"

namespace kinema::surface {

struct MeshCheck {
  std::size_t open_edges = 0;         // used by one triangle
  std::size_t overused_edges = 0;     // used by more than two
  std::size_t misoriented_edges = 0;  // two triangles running the same way along it
  std::size_t degenerate = 0;         // a triangle with a repeated vertex
  long euler_characteristic = 0;
};

inline MeshCheck check_closed_and_oriented(const SurfaceMesh& mesh) {
  MeshCheck c;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> edges;  // (lo, hi) -> (lo->hi, hi->lo) uses
  for (const auto& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++c.degenerate;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      ++(a < b ? e.first : e.second);
    }
  }
  for (const auto& [key, uses] : edges) {
    const int total = uses.first + uses.second;
    if (total == 1) ++c.open_edges;
    if (total > 2) ++c.overused_edges;
    if (total == 2 && uses.first != 1) ++c.misoriented_edges;
  }
  c.euler_characteristic = static_cast<long>(mesh.positions.size()) - static_cast<long>(edges.size()) + static_cast<long>(mesh.triangles.size());
  return c;
}

}  // namespace kinema::surface
