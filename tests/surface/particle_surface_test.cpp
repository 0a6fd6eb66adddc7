// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/surface/particle_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include "kinema/core/random.h"
#include "kinema/core/task.h"
#include "kinema/core/triangle_mesh.h"
#include "kinema/surface/mesh_io.h"
#include "surface/mesh_checks.h"

namespace kinema::surface {
namespace {

struct Cloud {
  std::vector<float> x, y, z;
  void add(glm::vec3 p) {
    x.push_back(p.x);
    y.push_back(p.y);
    z.push_back(p.z);
  }
};

// A block of nx x ny x nz particles at spacing 2r, its first at `corner`.
Cloud block(glm::ivec3 count, float r, glm::vec3 corner) {
  Cloud c;
  for (int k = 0; k < count.z; ++k) {
    for (int j = 0; j < count.y; ++j) {
      for (int i = 0; i < count.x; ++i) c.add(corner + 2.0F * r * glm::vec3(i, j, k));
    }
  }
  return c;
}

// The particles of a lattice at spacing 2r inside a ball.
Cloud ball(float radius, float r, glm::vec3 centre) {
  Cloud c;
  const int n = static_cast<int>(radius / (2.0F * r)) + 1;
  for (int k = -n; k <= n; ++k) {
    for (int j = -n; j <= n; ++j) {
      for (int i = -n; i <= n; ++i) {
        const glm::vec3 p = 2.0F * r * glm::vec3(i, j, k);
        if (glm::length(p) <= radius) c.add(centre + p);
      }
    }
  }
  return c;
}

TEST(ParticleSurface, MeshesABlockOfParticlesClosedAndOutwardFacing) {
  const float r = 0.01F;
  const Cloud c = block({12, 7, 9}, r, glm::vec3(0.3F, -0.2F, 1.0F));
  for (const FieldKind field : {FieldKind::ZhuBridson2005, FieldKind::ColourField}) {
    ParticleSurfaceDesc d;
    d.particle_radius = r;
    d.field = field;
    ParticleSurfaceStats stats;
    const auto mesh = particle_surface(c.x, c.y, c.z, d, nullptr, &stats);
    ASSERT_TRUE(mesh) << mesh.error().message;
    const auto check = check_closed_and_oriented(*mesh);
    EXPECT_EQ(check.open_edges, 0U) << to_string(field);
    EXPECT_EQ(check.overused_edges, 0U) << to_string(field);
    EXPECT_EQ(check.misoriented_edges, 0U) << to_string(field);
    EXPECT_EQ(check.euler_characteristic, 2) << to_string(field);
    // The block's particles stand for (12 x 7 x 9) cubes of side 2r: the mesh's volume is theirs
    // within the rounding of its edges and corners (the fields round a box's edges by about r).
    const double volume = 12.0 * 7.0 * 9.0 * 8.0 * r * r * r;
    EXPECT_NEAR(mesh->volume() / volume, 1.0, 0.12) << to_string(field);
    // Normals face out: from the block's centre towards the vertex, on the whole.
    const glm::vec3 centre = glm::vec3(0.3F, -0.2F, 1.0F) + r * glm::vec3(11.0F, 6.0F, 8.0F);
    for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
      ASSERT_GT(glm::dot(mesh->normals[i], mesh->positions[i] - centre), 0.0F) << to_string(field);
    }
    EXPECT_GT(stats.blocks, 0U);
    EXPECT_GT(stats.surface_blocks, 0U);
    EXPECT_LE(stats.surface_blocks, stats.blocks + 7 * stats.blocks);
  }
}

TEST(ParticleSurface, MeshesABallOfParticlesNearItsArea) {
  const float r = 0.005F, radius = 0.1F;
  const Cloud c = ball(radius, r, glm::vec3(0.02F, 0.5F, -0.1F));
  ParticleSurfaceDesc d;
  d.particle_radius = r;
  const auto mesh = particle_surface(c.x, c.y, c.z, d);
  ASSERT_TRUE(mesh);
  const auto check = check_closed_and_oriented(*mesh);
  EXPECT_EQ(check.open_edges, 0U);
  EXPECT_EQ(check.misoriented_edges, 0U);
  EXPECT_EQ(check.euler_characteristic, 2);
  // The particles fill the ball's volume (one cube of side 2r each): the surface is the ball's
  // within a particle's radius.
  const double equivalent = std::cbrt(static_cast<double>(c.x.size()) * 8.0 * r * r * r * 3.0 / (4.0 * std::numbers::pi));
  EXPECT_NEAR(std::sqrt(mesh->area() / (4.0 * std::numbers::pi)), equivalent, r);
  EXPECT_NEAR(std::cbrt(mesh->volume() * 3.0 / (4.0 * std::numbers::pi)), equivalent, r);
}

TEST(ParticleSurface, SeparatesDropsFartherApartThanTheKernel) {
  const float r = 0.01F;
  Cloud c = ball(0.05F, r, glm::vec3(0.0F));
  const Cloud other = ball(0.05F, r, glm::vec3(0.2F, 0.0F, 0.0F));
  c.x.insert(c.x.end(), other.x.begin(), other.x.end());
  c.y.insert(c.y.end(), other.y.begin(), other.y.end());
  c.z.insert(c.z.end(), other.z.begin(), other.z.end());
  ParticleSurfaceDesc d;
  d.particle_radius = r;
  const auto mesh = particle_surface(c.x, c.y, c.z, d);
  ASSERT_TRUE(mesh);
  EXPECT_EQ(check_closed_and_oriented(*mesh).euler_characteristic, 4);  // two spheres
}

TEST(ParticleSurface, GivesTheSameMeshOnAnyThreadCount) {
  const Cloud c = ball(0.12F, 0.006F, glm::vec3(0.5F));
  ParticleSurfaceDesc d;
  d.particle_radius = 0.006F;
  d.voxel = 0.004F;
  TaskSystem two(2), three(3);
  const auto one = particle_surface(c.x, c.y, c.z, d), a = particle_surface(c.x, c.y, c.z, d, &two),
             b = particle_surface(c.x, c.y, c.z, d, &three);
  ASSERT_TRUE(one && a && b);
  EXPECT_EQ(one->positions, a->positions);
  EXPECT_EQ(one->triangles, a->triangles);
  EXPECT_EQ(one->positions, b->positions);
  EXPECT_EQ(one->normals, b->normals);
}

TEST(ParticleSurface, RefusesBadInputNamingIt) {
  Cloud c = block({3, 3, 3}, 0.01F, glm::vec3(0.0F));
  ParticleSurfaceDesc d;
  d.particle_radius = 0.01F;
  c.y[13] = std::nanf("");
  auto m = particle_surface(c.x, c.y, c.z, d);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("particle 13"), std::string::npos) << m.error().message;
  c.y[13] = 0.0F;
  d.particle_radius = -1.0F;
  EXPECT_FALSE(particle_surface(c.x, c.y, c.z, d));
  d.particle_radius = 0.01F;
  d.voxel = 1.0e-4F;
  EXPECT_FALSE(particle_surface(c.x, c.y, c.z, d));  // under r / 8
  d.voxel = 0.0F;
  d.kernel_radius = 0.005F;
  EXPECT_FALSE(particle_surface(c.x, c.y, c.z, d));  // below r
  d.kernel_radius = 0.0F;
  c.x[0] = 5.0e5F;  // 50 million voxels across
  m = particle_surface(c.x, c.y, c.z, d);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("2^21 voxels"), std::string::npos) << m.error().message;
  c.x[0] = 30.0F;  // fine, and far: two pieces
  d.max_blocks = 10;
  m = particle_surface(c.x, c.y, c.z, d);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("max_blocks"), std::string::npos) << m.error().message;
  const std::vector<float> none;
  const auto empty = particle_surface(none, none, none, d);
  ASSERT_TRUE(empty);
  EXPECT_TRUE(empty->triangles.empty());
}

TEST(MeshFiles, ReadBackAsTheSameMesh) {
  const Cloud c = block({4, 4, 4}, 0.01F, glm::vec3(0.1F));
  ParticleSurfaceDesc d;
  d.particle_radius = 0.01F;
  const auto mesh = particle_surface(c.x, c.y, c.z, d);
  ASSERT_TRUE(mesh);
  const auto obj = obj_from_text(mesh_bytes(*mesh, MeshFormat::Obj));
  const auto ply = ply_from_bytes(mesh_bytes(*mesh, MeshFormat::Ply));
  ASSERT_TRUE(obj && ply);
  EXPECT_EQ(ply->positions, mesh->positions);  // binary: exact
  EXPECT_EQ(ply->triangles, mesh->triangles);
  EXPECT_EQ(obj->triangles, mesh->triangles);
  ASSERT_EQ(obj->positions.size(), mesh->positions.size());
  for (std::size_t i = 0; i < mesh->positions.size(); ++i) EXPECT_EQ(obj->positions[i], mesh->positions[i]);  // %.9g round-trips
  EXPECT_FALSE(mesh_format_for("surface.stl"));
  EXPECT_TRUE(mesh_format_for("SURFACE.PLY"));
}

}  // namespace
}  // namespace kinema::surface

namespace kinema::surface {
namespace {

TEST(SurfaceOutput, ReadsASceneSurfaceObjectAndNamesItsBadFields) {
  const auto out = surface_output_from_json(R"({"voxel": 0.002, "kernelRadius": 0.012, "field": "colour", "iso": 0.6, "format": "obj"})", 0.003F);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(out->desc.particle_radius, 0.003F);
  EXPECT_EQ(out->desc.voxel, 0.002F);
  EXPECT_EQ(out->desc.kernel_radius, 0.012F);
  EXPECT_EQ(out->desc.field, FieldKind::ColourField);
  EXPECT_EQ(out->desc.iso, 0.6F);
  EXPECT_EQ(out->format, MeshFormat::Obj);
  const auto defaults = surface_output_from_json("{}", 0.003F);
  ASSERT_TRUE(defaults);
  EXPECT_EQ(defaults->format, MeshFormat::Ply);
  EXPECT_EQ(defaults->desc.field, FieldKind::ZhuBridson2005);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {R"({"iso": 2})", "surface.iso: expected a number from"},
           {R"({"field": "smooth"})", "surface.field: expected \"zhu-bridson\" or \"colour\", found \"smooth\""},
           {R"({"format": "stl"})", "surface.format: expected \"ply\" or \"obj\""},
           {R"({"voxel": 1e-6})", "surface.voxel: expected a number from"},
           {R"({"colour": true})", "surface.colour: not a field here"},
           {"[1]", "surface: expected an object"}}) {
    const auto bad = surface_output_from_json(text, 0.003F);
    ASSERT_FALSE(bad) << text;
    EXPECT_NE(bad.error().message.find(message), std::string::npos) << bad.error().message;
  }
}

}  // namespace
}  // namespace kinema::surface

namespace kinema::surface {
namespace {

// The distances of a mesh's vertices from a centre: their mean and standard deviation.
std::pair<double, double> radial_spread(const SurfaceMesh& mesh, glm::vec3 centre) {
  double sum = 0.0, sum2 = 0.0;
  for (const auto& p : mesh.positions) {
    const double d = glm::length(p - centre);
    sum += d;
    sum2 += d * d;
  }
  const double n = static_cast<double>(mesh.positions.size()), mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
}

// The mesh's bumpiness: the mean distance of a vertex from the mean of its neighbours.
double roughness(const SurfaceMesh& mesh) {
  std::vector<std::set<std::uint32_t>> around(mesh.positions.size());
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      around[t[k]].insert(t[(k + 1) % 3]);
      around[t[(k + 1) % 3]].insert(t[k]);
    }
  }
  double sum = 0.0;
  for (std::size_t v = 0; v < around.size(); ++v) {
    glm::dvec3 mean(0.0);
    for (const auto u : around[v]) mean += glm::dvec3(mesh.positions[u]);
    sum += glm::length(mean / static_cast<double>(around[v].size()) - glm::dvec3(mesh.positions[v]));
  }
  return sum / static_cast<double>(around.size());
}

TEST(TaubinSmoothing, SmoothsAParticleBallWithoutShrinkingItOrChangingItsTriangles) {
  const float r = 0.005F;
  const glm::vec3 centre(0.1F, 0.2F, 0.3F);
  const Cloud c = ball(0.08F, r, centre);
  ParticleSurfaceDesc d;
  d.particle_radius = r;
  d.voxel = 0.5F * r;  // fine enough to show the particles' bumps
  const auto rough = particle_surface(c.x, c.y, c.z, d);
  d.smoothing_iterations = 10;
  TaskSystem two(2);
  const auto smooth = particle_surface(c.x, c.y, c.z, d), smooth2 = particle_surface(c.x, c.y, c.z, d, &two);
  ASSERT_TRUE(rough && smooth && smooth2);
  EXPECT_EQ(smooth->triangles, rough->triangles);
  EXPECT_EQ(smooth->positions, smooth2->positions);  // any thread count
  EXPECT_LT(roughness(*smooth), 0.5 * roughness(*rough)) << roughness(*rough) << " -> " << roughness(*smooth);
  const double mean0 = radial_spread(*rough, centre).first, mean1 = radial_spread(*smooth, centre).first;
  EXPECT_NEAR(mean1 / mean0, 1.0, 0.01);  // no shrinking to speak of
  EXPECT_NEAR(smooth->volume() / rough->volume(), 1.0, 0.03);
  const auto check = check_closed_and_oriented(*smooth);
  EXPECT_EQ(check.open_edges + check.misoriented_edges, 0U);
  for (std::size_t i = 0; i < smooth->positions.size(); ++i) {
    ASSERT_NEAR(glm::length(smooth->normals[i]), 1.0F, 1e-4F);
    ASSERT_GT(glm::dot(smooth->normals[i], smooth->positions[i] - centre), 0.0F);
  }
  // Plain Laplacian smoothing (mu = 0) shrinks the same ball: what Taubin's second step is for.
  SurfaceMesh laplace = *rough;
  taubin_smooth(laplace, 10, 0.5F, 0.0F);
  EXPECT_LT(radial_spread(laplace, centre).first, radial_spread(*smooth, centre).first);
  d.smoothing_iterations = 101;
  EXPECT_FALSE(particle_surface(c.x, c.y, c.z, d));
}

}  // namespace
}  // namespace kinema::surface

namespace kinema::surface {
namespace {

// A sheet one particle thick, jittered: isotropic kernels make a bump per particle, Yu and Turk's
// flatten it along the sheet.
TEST(AnisotropicKernels, FlattenASheetOfParticlesThatIsotropicKernelsLeaveBumpy) {
  const float r = 0.005F;
  Cloud c;
  Pcg32 rng(3);
  for (int k = 0; k < 8; ++k) {  // PROBE
    for (int j = 0; j < 24; ++j) {
      for (int i = 0; i < 24; ++i) {
        c.add(glm::vec3(2.0F * r * static_cast<float>(i), 2.0F * r * static_cast<float>(k), 2.0F * r * static_cast<float>(j)) +
              0.3F * r * glm::vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)));
      }
    }
  }
  ParticleSurfaceDesc d;
  d.particle_radius = r;
  d.voxel = 0.5F * r;
  d.field = FieldKind::ColourField;
  const auto iso = particle_surface(c.x, c.y, c.z, d);
  d.field = FieldKind::AnisotropicYuTurk2013;
  TaskSystem two(2);
  const auto aniso = particle_surface(c.x, c.y, c.z, d), aniso2 = particle_surface(c.x, c.y, c.z, d, &two);
  ASSERT_TRUE(iso && aniso && aniso2) << (aniso ? "" : aniso.error().message);
  EXPECT_EQ(aniso->positions, aniso2->positions);
  EXPECT_EQ(aniso->triangles, aniso2->triangles);
  const auto check = check_closed_and_oriented(*aniso);
  EXPECT_EQ(check.open_edges + check.misoriented_edges + check.overused_edges, 0U);
  // The top face, away from the sheet's edges: how far its vertices stray from their mean height.
  const auto top_spread = [&](const SurfaceMesh& m) {
    double sum = 0.0, sum2 = 0.0;
    int count = 0;
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      const glm::vec3 p = m.positions[v];
      if (m.normals[v].y < 0.7F || p.x < 0.05F || p.x > 0.18F || p.z < 0.05F || p.z > 0.18F) continue;
      sum += p.y;
      sum2 += static_cast<double>(p.y) * p.y;
      ++count;
    }
    const double mean = sum / count;
    return std::sqrt(std::max(0.0, sum2 / count - mean * mean));
  };
  EXPECT_LT(top_spread(*aniso), 0.5 * top_spread(*iso)) << top_spread(*iso) << " -> " << top_spread(*aniso);
  EXPECT_LT(roughness(*aniso), roughness(*iso));
  EXPECT_NEAR(aniso->volume() / iso->volume(), 1.0, 0.25);
  std::string name(to_string(FieldKind::AnisotropicYuTurk2013));
  FieldKind k{};
  EXPECT_TRUE(field_kind_from_string(name, k));
  EXPECT_EQ(k, FieldKind::AnisotropicYuTurk2013);
}

}  // namespace
}  // namespace kinema::surface
