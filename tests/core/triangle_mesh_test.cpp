// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/triangle_mesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "kinema/core/random.h"

namespace kinema {
namespace {

// The unit cube [0, 1]^3 as six quads (OBJ's 1-based indices, one face with relative indices).
constexpr const char* kCube = R"(# a cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vn 0 0 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 1 5 8 4
f -7//1 -6//1 -2//1 -3//1
)";

TEST(ObjReader, ReadsPolygonsAsFansWithRelativeAndSlashedIndices) {
  auto mesh = obj_from_text(kCube, "cube.obj");
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_EQ(mesh->positions.size(), 8U);
  EXPECT_EQ(mesh->triangles.size(), 12U);
  EXPECT_NEAR(mesh->area(), 6.0, 1e-12);
  // The last face, -7 -6 -2 -3 with 8 vertices read: vertices 2, 3, 7, 6 (1-based).
  EXPECT_EQ(mesh->triangles[10], (std::array<std::uint32_t, 3>{1, 2, 6}));
}

TEST(ObjReader, NamesTheFileAndLineOfABadStatement) {
  EXPECT_EQ(obj_from_text("v 0 0 0\nv 1 0 0\nf 1 2 3\n", "a.obj").error().message, "a.obj:3: vertex 3 does not exist (2 read so far)");
  EXPECT_EQ(obj_from_text("v 0 0 zero\n", "b.obj").error().message, "b.obj:1: expected three finite numbers after v, found \"zero\"");
  EXPECT_EQ(obj_from_text("v 0 0 0\nv 1 0 0\nf 1 2\n", "c.obj").error().message, "c.obj:3: a face needs at least 3 vertices, found 2");
  EXPECT_EQ(obj_from_text("v 0 0 0\n", "d.obj").error().message, "d.obj: no faces (f lines) found");
  EXPECT_EQ(read_obj_file("/nonexistent/e.obj").error().message, "/nonexistent/e.obj: cannot open the file");
  // Found by the fuzzer: a coordinate of 6.7e36 m overflowed the grid's float arithmetic to NaN.
  EXPECT_EQ(obj_from_text("v 6666666666666666666666666666666666660 0 5\nv 1 0 0\nv 1 1 0\nf 1 2 3\n", "far.obj").error().message,
            "far.obj:1: a coordinate beyond 1e9 m (6666666666666666666666666666666666660)");
  TriangleMesh far;
  far.positions = {{6.0e36F, 0, 5}, {1, 0, 0}, {1, 1, 0}};
  far.triangles = {{0, 1, 2}};
  EXPECT_EQ(far.validate().error().message.rfind("vertex 0: a coordinate beyond 1e9 m", 0), 0U);
  EXPECT_FALSE(TriangleGrid::build(far));
  EXPECT_FALSE(SurfaceSampler::build(far));
}

TEST(SegmentTriangle, CrossesInsideAndMissesOutsideFromEitherSide) {
  const glm::vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_FLOAT_EQ(*segment_triangle({0.25F, 0.25F, -1.0F}, {0.25F, 0.25F, 3.0F}, a, b, c), 0.25F);
  EXPECT_FLOAT_EQ(*segment_triangle({0.25F, 0.25F, 1.0F}, {0.25F, 0.25F, -1.0F}, a, b, c), 0.5F);
  EXPECT_FALSE(segment_triangle({0.75F, 0.75F, -1.0F}, {0.75F, 0.75F, 1.0F}, a, b, c));  // beyond the hypotenuse
  EXPECT_FALSE(segment_triangle({0.25F, 0.25F, 0.5F}, {0.25F, 0.25F, 2.0F}, a, b, c));   // stops short
  EXPECT_FALSE(segment_triangle({0.0F, 0.0F, 1.0F}, {1.0F, 1.0F, 1.0F}, a, b, c));       // parallel
}

TEST(TriangleGrid, FindsTheSameFirstHitAsEveryTriangleTestedInTurn) {
  // A bumpy surface of 2 x 40 x 40 triangles; random segments, the grid against brute force.
  TriangleMesh m;
  const int n = 40;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = static_cast<float>(i) / n, z = static_cast<float>(j) / n;
      m.positions.push_back({x, 0.1F * std::sin(7.0F * x) * std::cos(5.0F * z), z});
    }
  for (std::uint32_t j = 0; j < n; ++j)
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t v = j * (n + 1) + i;
      m.triangles.push_back({v, v + 1, v + n + 2});
      m.triangles.push_back({v, v + n + 2, v + n + 1});
    }
  auto grid = TriangleGrid::build(m);
  ASSERT_TRUE(grid) << grid.error().message;
  Pcg32 rng(3);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const glm::vec3 p0(rng.uniform_float() * 1.2F - 0.1F, rng.uniform_float() * 0.6F - 0.3F, rng.uniform_float() * 1.2F - 0.1F);
    const glm::vec3 p1 = p0 + glm::vec3(rng.uniform_float() - 0.5F, rng.uniform_float() - 0.5F, rng.uniform_float() - 0.5F) * 0.4F;
    std::optional<float> best;
    for (const auto& t : m.triangles) {
      const auto hit = segment_triangle(p0, p1, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
      if (hit && (!best || *hit < *best)) best = hit;
    }
    const auto got = grid->first_hit(p0, p1);
    ASSERT_EQ(got.has_value(), best.has_value()) << k;
    if (best) {
      ++hits;
      EXPECT_FLOAT_EQ(got->t, *best);
      EXPECT_GT(glm::dot(got->normal, p0 - m.positions[m.triangles[got->triangle][0]]), 0.0F) << "the normal faces the start";
    }
  }
  EXPECT_GT(hits, 200);
}

TEST(SurfaceSampler, SpreadsPointsByArea) {
  // Two triangles, one three times the other's area: a quarter of the points land on the small one.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {5, 0, 0}, {2, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  auto sampler = SurfaceSampler::build(m);
  ASSERT_TRUE(sampler);
  Pcg32 rng(9);
  int small = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    glm::vec3 p, normal;
    sampler->sample(rng.uniform_float(), rng.uniform_float(), rng.uniform_float(), p, normal);
    EXPECT_FLOAT_EQ(std::abs(normal.z), 1.0F);
    if (p.x <= 1.0F) {
      ++small;
      EXPECT_LE(p.x + p.y, 1.0F + 1e-6F);
    }
  }
  EXPECT_NEAR(static_cast<double>(small) / n, 0.25, 0.01);
  TriangleMesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_FALSE(SurfaceSampler::build(flat));
}

}  // namespace
}  // namespace kinema
