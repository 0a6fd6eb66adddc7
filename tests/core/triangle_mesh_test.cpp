// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/triangle_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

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

// A unit cube as an OBJ (quads) and as the same mesh in PLY, ascii and binary in both byte orders
// (written here field by field as the PLY specification lays them out).
constexpr const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n";
constexpr float kCubeVertices[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr int kCubeFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

std::string cube_ply(const std::string& format) {
  // A double-precision x, an extra property and an extra element the reader must skip by size.
  std::string out = "ply\nformat " + format + " 1.0\ncomment unit cube\nelement vertex 8\nproperty double x\nproperty float y\n"
                    "property float z\nproperty uchar red\nelement face 6\nproperty list uchar int vertex_indices\n"
                    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const bool big = format == "binary_big_endian";
  const auto put = [&](const void* p, std::size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (big) std::reverse(b.begin(), b.end());
    out += b;
  };
  for (const auto& v : kCubeVertices) {
    if (format == "ascii") {
      out += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + " 255\n";
      continue;
    }
    const double x = v[0];
    put(&x, 8);
    put(&v[1], 4);
    put(&v[2], 4);
    out.push_back(static_cast<char>(255));
  }
  for (const auto& f : kCubeFaces) {
    if (format == "ascii") {
      out += "4 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + " " + std::to_string(f[3]) + "\n";
      continue;
    }
    out.push_back(4);
    for (const int i : f) put(&i, 4);
  }
  if (format == "ascii") {
    out += "0 1\n";
  } else {
    const int e[2] = {0, 1};
    put(&e[0], 4);
    put(&e[1], 4);
  }
  return out;
}

TEST(PlyReader, ReadsTheSameCubeAsObjInAsciiAndBothByteOrders) {
  const auto obj = obj_from_text(kCubeObj, "cube.obj");
  ASSERT_TRUE(obj.has_value()) << obj.error().message;
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    const auto ply = ply_from_bytes(cube_ply(format), "cube.ply");
    ASSERT_TRUE(ply.has_value()) << format << ": " << ply.error().message;
    ASSERT_EQ(ply->positions.size(), obj->positions.size()) << format;
    ASSERT_EQ(ply->triangles.size(), 12U) << format;
    for (std::size_t i = 0; i < ply->positions.size(); ++i) EXPECT_EQ(ply->positions[i], obj->positions[i]) << format;
    EXPECT_EQ(ply->triangles, obj->triangles) << format;
    EXPECT_DOUBLE_EQ(ply->area(), 6.0) << format;
  }
}

TEST(PlyReader, NamesTheFileAndPlaceOfWhatIsWrong) {
  const auto message = [](const std::string& text) {
    const auto r = ply_from_bytes(text, "bad.ply");
    return r ? std::string("(read)") : r.error().message;
  };
  EXPECT_EQ(message("solid cube\n"), "bad.ply: not a PLY file (it does not start with \"ply\")");
  EXPECT_EQ(message("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
            "bad.ply: the vertex element has no x, y and z");
  EXPECT_EQ(message("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
            "bad.ply: face 0: vertex index 3 is not below 3");
  // Found by the fuzzer: an index or a list count no integer type holds.
  EXPECT_EQ(message("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3.7e132\n"),
            "bad.ply: face 0: vertex index 3.7e+132 is not below 3");
  EXPECT_EQ(message("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\nnan 0 1 2\n"),
            "bad.ply: face 0: a bad list count");
  EXPECT_EQ(message("ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n\x01\x02"),
            "bad.ply: vertex 0: the file ends inside it (or a value is not a number)");
  EXPECT_EQ(message("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                    "end_header\nnan 0 0\n"),
            "bad.ply: vertex 0: a coordinate that is not finite or beyond 1e9 m");
  EXPECT_EQ(message("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"), "bad.ply:4: unknown property type \"quad\"");
  EXPECT_EQ(message("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"), "bad.ply: the header has no end_header");
  EXPECT_FALSE(read_ply_file("/nonexistent/cube.ply").has_value());
  EXPECT_FALSE(read_mesh_file("cube.stl").has_value());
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
