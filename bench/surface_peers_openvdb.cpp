// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include <tbb/global_control.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "surface_peers.h"

namespace kinema::bench {

namespace {

// The particle list ParticlesToLevelSet reads (its documented interface).
struct ParticleList {
  using PosType = openvdb::Vec3R;
  const std::vector<float>&x, &y, &z;
  openvdb::Real radius;
  [[nodiscard]] std::size_t size() const { return x.size(); }
  void getPos(std::size_t n, openvdb::Vec3R& p) const { p = openvdb::Vec3R(x[n], y[n], z[n]); }
  void getPosRad(std::size_t n, openvdb::Vec3R& p, openvdb::Real& r) const {
    getPos(n, p);
    r = radius;
  }
};

}  // namespace

PeerMesh openvdb_particle_surface(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z,
                                  float radius, float voxel, int threads) {
  static const bool initialised = [] {
    openvdb::initialize();
    return true;
  }();
  (void)initialised;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0);
  openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
  raster.setGrainSize(threads > 1 ? 1 : 0);  // 0: serial
  raster.rasterizeSpheres(ParticleList{x, y, z, radius});
  raster.finalize(true);
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0);
  return {points.size(), triangles.size() + 2 * quads.size()};
}

}  // namespace kinema::bench
