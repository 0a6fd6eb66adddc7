// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/surface/marching_cubes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <utility>

#include "kinema/core/random.h"
#include "kinema/core/task.h"
#include "surface/mesh_checks.h"

namespace kinema::surface {
namespace {

ScalarGrid sphere_grid(int n, glm::vec3 centre, float radius) {
  ScalarGrid g;
  g.dims = glm::ivec3(n);
  g.origin = glm::vec3(-1.0F);
  g.spacing = 2.0F / static_cast<float>(n - 1);
  g.values.resize(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const glm::vec3 p = g.origin + g.spacing * glm::vec3(i, j, k);
        g.values[static_cast<std::size_t>(i + n * (j + n * k))] = glm::length(p - centre) - radius;
      }
    }
  }
  return g;
}

TEST(CubeCases, UseExactlyTheEdgesTheSurfaceCrosses) {
  const auto& cases = cube_cases();
  for (unsigned c = 0; c < 256; ++c) {
    std::set<int> crossing, used;
    for (int e = 0; e < 12; ++e) {
      const bool a = ((c >> kEdgeCorners[e][0]) & 1U) != 0, b = ((c >> kEdgeCorners[e][1]) & 1U) != 0;
      if (a != b) crossing.insert(e);
    }
    for (int t = 0; t < cases[c].triangle_count; ++t) {
      for (const auto e : cases[c].triangles[t]) used.insert(e);
    }
    EXPECT_EQ(used, crossing) << "case " << c;
    // Inside one cube, every edge between two triangles' vertices that is not on a face of the cube
    // is shared by two triangles running opposite ways (each loop is one consistently wound fan).
    std::map<std::pair<int, int>, int> directed;
    for (int t = 0; t < cases[c].triangle_count; ++t) {
      const auto& tri = cases[c].triangles[t];
      for (int k = 0; k < 3; ++k) ++directed[{tri[k], tri[(k + 1) % 3]}];
    }
    for (const auto& [edge, count] : directed) {
      EXPECT_EQ(count, 1) << "case " << c << " winds edge " << edge.first << "-" << edge.second << " twice";
      // A diagonal (an edge with triangles on both sides) never joins two edges of one face: the
      // cube across it could draw the same one, giving the mesh an edge of four triangles.
      if (directed.contains({edge.second, edge.first})) {
        const auto& a = kEdgeCorners[edge.first];
        const auto& b = kEdgeCorners[edge.second];
        const unsigned all = a[0] & a[1] & b[0] & b[1], none = ~(a[0] | a[1] | b[0] | b[1]) & 7U;
        EXPECT_EQ(all | none, 0U) << "case " << c << " diagonal " << edge.first << "-" << edge.second;
      }
    }
  }
  EXPECT_EQ(cases[0].triangle_count, 0);
  EXPECT_EQ(cases[255].triangle_count, 0);
  EXPECT_EQ(cases[1].triangle_count, 1);    // one corner in: one triangle
  EXPECT_EQ(cases[3].triangle_count, 2);    // an edge's two corners: a quad
  EXPECT_EQ(cases[15].triangle_count, 2);   // a face's four corners: a plane
  EXPECT_EQ(cases[0x69].triangle_count, 4); // the checkerboard: four corners cut off
}

TEST(MarchingCubes, MeshesASphereToItsAreaAndVolumeWithinOnePercent) {
  const glm::vec3 centre(0.013F, -0.021F, 0.007F);
  const float radius = 0.8F;
  const auto mesh = marching_cubes(sphere_grid(128, centre, radius), 0.0F);
  ASSERT_TRUE(mesh) << mesh.error().message;
  const double area = 4.0 * std::numbers::pi * radius * radius, volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  EXPECT_NEAR(mesh->area() / area, 1.0, 0.01);
  EXPECT_NEAR(mesh->volume() / volume, 1.0, 0.01);
  // Tighter than the issue asks: linear interpolation on edges cuts chords a fraction of a voxel in.
  EXPECT_NEAR(mesh->area() / area, 1.0, 0.002);
  EXPECT_NEAR(mesh->volume() / volume, 1.0, 0.002);
  const auto check = check_closed_and_oriented(*mesh);
  EXPECT_EQ(check.open_edges, 0U);
  EXPECT_EQ(check.misoriented_edges, 0U);
  EXPECT_EQ(check.euler_characteristic, 2);
  float worst = 1.0F;
  for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
    worst = std::min(worst, glm::dot(mesh->normals[i], glm::normalize(mesh->positions[i] - centre)));
    ASSERT_NEAR(glm::length(mesh->positions[i] - centre), radius, 0.002F);
  }
  EXPECT_GT(worst, 0.999F);  // the field's gradient, facing out
}

TEST(MarchingCubes, MeshesATorusWithEulerCharacteristicZero) {
  ScalarGrid g = sphere_grid(64, glm::vec3(0.0F), 0.0F);
  for (int k = 0; k < 64; ++k) {
    for (int j = 0; j < 64; ++j) {
      for (int i = 0; i < 64; ++i) {
        const glm::vec3 p = g.origin + g.spacing * glm::vec3(i, j, k);
        const float q = std::hypot(p.x, p.z) - 0.6F;
        g.values[static_cast<std::size_t>(i + 64 * (j + 64 * k))] = std::hypot(q, p.y) - 0.25F;
      }
    }
  }
  const auto mesh = marching_cubes(g, 0.0F);
  ASSERT_TRUE(mesh);
  const auto check = check_closed_and_oriented(*mesh);
  EXPECT_EQ(check.open_edges, 0U);
  EXPECT_EQ(check.misoriented_edges, 0U);
  EXPECT_EQ(check.euler_characteristic, 0);
  const double volume = 2.0 * std::numbers::pi * std::numbers::pi * 0.6 * 0.25 * 0.25;
  EXPECT_NEAR(mesh->volume() / volume, 1.0, 0.01);
}

// Noise inside a shell of outside values: every ambiguous face and cube there is, and the mesh must
// still close (a face paired one way by one cube and the other way by its neighbour opens a crack).
TEST(MarchingCubes, ClosesAroundRandomFieldsWithEveryAmbiguousCase) {
  Pcg32 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 6 + trial;
    ScalarGrid g;
    g.dims = glm::ivec3(n, n + 1, n + 2);
    g.spacing = 0.1F;
    g.values.resize(static_cast<std::size_t>(n) * (n + 1) * (n + 2));
    for (int k = 0; k < n + 2; ++k) {
      for (int j = 0; j < n + 1; ++j) {
        for (int i = 0; i < n; ++i) {
          const bool shell = i == 0 || j == 0 || k == 0 || i == n - 1 || j == n || k == n + 1;
          g.values[static_cast<std::size_t>(i + n * (j + (n + 1) * k))] = shell ? 1.0F : static_cast<float>(rng.uniform(-1.0, 1.0));
        }
      }
    }
    const auto mesh = marching_cubes(g, 0.0F);
    ASSERT_TRUE(mesh);
    ASSERT_FALSE(mesh->triangles.empty());
    const auto check = check_closed_and_oriented(*mesh);
    EXPECT_EQ(check.open_edges, 0U) << "grid " << n;
    EXPECT_EQ(check.misoriented_edges, 0U) << "grid " << n;
    EXPECT_EQ(check.overused_edges, 0U) << "grid " << n;
    EXPECT_GT(mesh->volume(), 0.0);
  }
}

TEST(MarchingCubes, GivesTheSameMeshOnAnyThreadCount) {
  const ScalarGrid g = sphere_grid(70, glm::vec3(0.1F, 0.0F, -0.05F), 0.7F);
  const auto one = marching_cubes(g, 0.0F);
  TaskSystem two(2), four(4);
  const auto a = marching_cubes(g, 0.0F, &two), b = marching_cubes(g, 0.0F, &four);
  ASSERT_TRUE(one && a && b);
  EXPECT_EQ(one->positions, a->positions);
  EXPECT_EQ(one->normals, a->normals);
  EXPECT_EQ(one->triangles, a->triangles);
  EXPECT_EQ(one->triangles, b->triangles);
}

TEST(MarchingCubes, MeshesASurfaceThatLeavesTheGridOpenAtItsFaces) {
  // A plane y = 0.37 across the whole grid: one quad per column of cells, open at the grid's sides.
  ScalarGrid g;
  g.dims = glm::ivec3(9, 5, 17);  // 8 x 16 columns; the last block along z owns only the far face
  g.spacing = 0.25F;
  g.values.resize(9 * 5 * 17);
  for (int k = 0; k < 17; ++k) {
    for (int j = 0; j < 5; ++j) {
      for (int i = 0; i < 9; ++i) g.values[static_cast<std::size_t>(i + 9 * (j + 5 * k))] = 0.25F * static_cast<float>(j) - 0.37F;
    }
  }
  const auto mesh = marching_cubes(g, 0.0F);
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->triangles.size(), 2U * 8 * 16);
  EXPECT_EQ(mesh->positions.size(), 9U * 17);
  EXPECT_NEAR(mesh->area(), 2.0 * 4.0, 1e-5);
  for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
    EXPECT_NEAR(mesh->positions[i].y, 0.37F, 1e-6F);
    EXPECT_NEAR(mesh->normals[i].y, 1.0F, 1e-6F);  // towards growing f
  }
}

TEST(MarchingCubes, RefusesMalformedGridsNamingTheProblem) {
  ScalarGrid g = sphere_grid(8, glm::vec3(0.0F), 0.5F);
  g.values[3 + 8 * (2 + 8 * 5)] = std::nanf("");
  auto m = marching_cubes(g, 0.0F);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("node (3, 2, 5)"), std::string::npos) << m.error().message;
  g.values.pop_back();
  EXPECT_FALSE(marching_cubes(g, 0.0F));
  g = sphere_grid(8, glm::vec3(0.0F), 0.5F);
  g.spacing = 0.0F;
  EXPECT_FALSE(marching_cubes(g, 0.0F));
  g.spacing = 0.1F;
  g.dims.y = 1;
  EXPECT_FALSE(marching_cubes(g, 0.0F));
  g = sphere_grid(8, glm::vec3(0.0F), 0.5F);
  EXPECT_FALSE(marching_cubes(g, INFINITY));
  EXPECT_TRUE(marching_cubes(g, 0.0F));
}

}  // namespace
}  // namespace kinema::surface
