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
  const auto aniso = surface_output_from_json(R"({"field": "anisotropic", "anisotropicSmoothing": 0.7})", 0.003F);
  ASSERT_TRUE(aniso) << aniso.error().message;
  EXPECT_EQ(aniso->desc.field, FieldKind::AnisotropicYuTurk2013);
  EXPECT_EQ(aniso->desc.anisotropic_smoothing, 0.7F);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {R"({"iso": 2})", "surface.iso: expected a number from"},
           {R"({"field": "smooth"})", "surface.field: expected \"zhu-bridson\", \"colour\" or \"anisotropic\", found \"smooth\""},
           {R"({"anisotropicSmoothing": 1.5})", "surface.anisotropicSmoothing: expected a number from"},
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

// The spread (standard deviation) of the heights of the upward-facing vertices over the middle of
// a patch 0.24 m square, and their mean height.
std::pair<double, double> top_face(const SurfaceMesh& m) {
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
  return {mean, std::sqrt(std::max(0.0, sum2 / count - mean * mean))};
}

// Particles 2r apart on a lattice of nx x ny x nz, each jittered by up to `jitter` r along each axis.
Cloud jittered_lattice(int nx, int ny, int nz, float r, float jitter, std::uint64_t seed) {
  Cloud c;
  Pcg32 rng(seed);
  for (int k = 0; k < ny; ++k) {
    for (int j = 0; j < nz; ++j) {
      for (int i = 0; i < nx; ++i) {
        c.add(2.0F * r * glm::vec3(static_cast<float>(i), static_cast<float>(k), static_cast<float>(j)) +
              jitter * r * glm::vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)));
      }
    }
  }
  return c;
}

// The particles' description at voxel r / 2 and R = 4r with the given field.
ParticleSurfaceDesc half_voxel(float r, FieldKind field) {
  ParticleSurfaceDesc d;
  d.particle_radius = r;
  d.voxel = 0.5F * r;
  d.field = field;
  return d;
}

// Yu and Turk's claim: a flat face of jittered particles comes out flat where isotropic kernels of
// the same radius leave a bump per particle. A block 24 x 8 x 24 particles (r = 5 mm, jitter 0.3 r,
// voxel r / 2, R = 4r): the colour field's top face has a height spread of 0.54 mm.
TEST(AnisotropicKernels, FlattenTheTopOfAJitteredBlock) {
  const float r = 0.005F;
  const Cloud c = jittered_lattice(24, 8, 24, r, 0.3F, 3);
  const auto iso = particle_surface(c.x, c.y, c.z, half_voxel(r, FieldKind::ColourField));
  ASSERT_TRUE(iso);
  ParticleSurfaceDesc d = half_voxel(r, FieldKind::AnisotropicYuTurk2013);
  TaskSystem two(2);
  const auto aniso = particle_surface(c.x, c.y, c.z, d), aniso2 = particle_surface(c.x, c.y, c.z, d, &two);
  ASSERT_TRUE(aniso && aniso2) << (aniso ? "" : aniso.error().message);
  EXPECT_EQ(aniso->positions, aniso2->positions);  // any thread count, the same mesh
  EXPECT_EQ(aniso->triangles, aniso2->triangles);
  const auto check = check_closed_and_oriented(*aniso);
  EXPECT_EQ(check.open_edges + check.misoriented_edges + check.overused_edges, 0U);
  EXPECT_EQ(check.euler_characteristic, 2);
  const double iso_spread = top_face(*iso).second;
  EXPECT_GT(iso_spread, 0.4e-3);  // the comparison means something: isotropic kernels leave bumps
  // By default the centres stay: the kernels' shapes alone flatten it (measured 0.33 mm), keeping
  // the volume.
  EXPECT_LT(top_face(*aniso).second, 0.7 * iso_spread);
  EXPECT_LT(roughness(*aniso), roughness(*iso));
  EXPECT_NEAR(aniso->volume() / iso->volume(), 1.0, 0.02);
  // Centres moved half way to their neighbours' mean: under half the spread (0.24 mm), the block
  // shrunk by its faces' centres moving inwards (0.80 of the colour field's volume).
  d.anisotropic_smoothing = 0.5F;
  const auto moved = particle_surface(c.x, c.y, c.z, d);
  ASSERT_TRUE(moved);
  EXPECT_LT(top_face(*moved).second, 0.5 * iso_spread);
  EXPECT_NEAR(moved->volume() / iso->volume(), 0.8, 0.06);
}

// A sheet one particle thick (jitter 0.2 r): closed, and flatter and thinner than with isotropic
// kernels (measured: its top at 0.79 r with a spread of 0.044 r, against 0.96 r and 0.086 r).
TEST(AnisotropicKernels, MakeAThinSheetFlat) {
  const float r = 0.005F;
  const Cloud c = jittered_lattice(24, 1, 24, r, 0.2F, 5);
  const auto iso = particle_surface(c.x, c.y, c.z, half_voxel(r, FieldKind::ColourField));
  const auto aniso = particle_surface(c.x, c.y, c.z, half_voxel(r, FieldKind::AnisotropicYuTurk2013));
  ASSERT_TRUE(iso && aniso);
  const auto check = check_closed_and_oriented(*aniso);
  EXPECT_EQ(check.open_edges + check.misoriented_edges + check.overused_edges, 0U);
  EXPECT_EQ(check.euler_characteristic, 2);
  EXPECT_NEAR(aniso->area() / (2.0 * 0.24 * 0.24), 1.0, 0.08);  // two faces of the sheet
  const auto [iso_top, iso_spread] = top_face(*iso);
  const auto [top, spread] = top_face(*aniso);
  EXPECT_LT(spread, 0.6 * iso_spread);
  EXPECT_LT(top, iso_top);
  EXPECT_GT(top, 0.5 * r);
}

// Lone particles (spray): the colour field at R = 4r never reaches 1/2 around one (its peak is
// (2r)^3 W(0) = 1/pi), so they vanish; Yu and Turk's R / 2 ball for a particle with under 25
// neighbours keeps each as a drop of about its own volume.
TEST(AnisotropicKernels, KeepLoneParticlesAsDrops) {
  const float r = 0.005F;
  Cloud c;
  for (int k = 0; k < 3; ++k) c.add(glm::vec3(0.1F * static_cast<float>(k), 0.02F, -0.03F));
  const auto iso = particle_surface(c.x, c.y, c.z, half_voxel(r, FieldKind::ColourField));
  ASSERT_TRUE(iso);
  EXPECT_TRUE(iso->triangles.empty());
  const auto aniso = particle_surface(c.x, c.y, c.z, half_voxel(r, FieldKind::AnisotropicYuTurk2013));
  ASSERT_TRUE(aniso);
  const auto check = check_closed_and_oriented(*aniso);
  EXPECT_EQ(check.open_edges + check.misoriented_edges + check.overused_edges, 0U);
  EXPECT_EQ(check.euler_characteristic, 6);  // three spheres
  const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(aniso->volume() / (3.0 * ball), 1.15, 0.1);
}

// The sweep holds a few layers of blocks at a time: a column four times as long along z holds no
// more of them at once, though it reaches over three times as many.
TEST(ParticleSurface, HoldsTheFieldOfAFewLayersOfBlocksAtATime) {
  const float r = 0.005F;
  ParticleSurfaceDesc d;
  d.particle_radius = r;
  ParticleSurfaceStats short_stats, long_stats;
  const Cloud short_column = jittered_lattice(16, 16, 16, r, 0.2F, 7), long_column = jittered_lattice(16, 16, 64, r, 0.2F, 7);
  const auto short_mesh = particle_surface(short_column.x, short_column.y, short_column.z, d, nullptr, &short_stats);
  const auto long_mesh = particle_surface(long_column.x, long_column.y, long_column.z, d, nullptr, &long_stats);
  ASSERT_TRUE(short_mesh && long_mesh);
  EXPECT_EQ(check_closed_and_oriented(*long_mesh).euler_characteristic, 2);
  EXPECT_GT(long_stats.blocks, 3 * short_stats.blocks) << short_stats.blocks << " " << long_stats.blocks;
  EXPECT_LE(long_stats.peak_held_blocks, short_stats.peak_held_blocks + short_stats.peak_held_blocks / 10);
  EXPECT_LT(2 * long_stats.peak_held_blocks, long_stats.blocks);
  EXPECT_GT(long_stats.peak_held_blocks, 0U);
}

TEST(AnisotropicKernels, AreNamedAndRefuseABadSmoothing) {
  FieldKind k{};
  EXPECT_TRUE(field_kind_from_string(to_string(FieldKind::AnisotropicYuTurk2013), k));
  EXPECT_EQ(k, FieldKind::AnisotropicYuTurk2013);
  EXPECT_EQ(to_string(FieldKind::AnisotropicYuTurk2013), "anisotropic");
  const Cloud c = jittered_lattice(4, 4, 4, 0.01F, 0.0F, 1);
  ParticleSurfaceDesc d;
  d.field = FieldKind::AnisotropicYuTurk2013;
  for (const float bad : {-0.1F, 1.5F, NAN}) {
    d.anisotropic_smoothing = bad;
    const auto m = particle_surface(c.x, c.y, c.z, d);
    ASSERT_FALSE(m);
    EXPECT_NE(m.error().message.find("anisotropic_smoothing"), std::string::npos);
  }
}

}  // namespace
}  // namespace kinema::surface
