// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The surface benchmarks' peers (issue 6), compiled in only where their Debian packages are installed
// (libvtk9-dev, libopenvdb-dev); Kinema itself never needs them. Each takes the same input as
// Kinema's benchmark of the same name and reports its mesh's vertex and triangle counts.
#include <cstddef>
#include <vector>

namespace kinema::bench {

struct PeerMesh {
  std::size_t vertices = 0, triangles = 0;
};

/// VTK's vtkFlyingEdges3D (flying = true) or vtkMarchingCubes over a grid of n^3 float values (x
/// fastest, spacing h), at iso 0 with normals, on `threads` threads (vtkSMPTools).
struct VtkSurface {
  VtkSurface(const std::vector<float>& values, int n, float h, bool flying, int threads);
  ~VtkSurface();
  VtkSurface(const VtkSurface&) = delete;
  VtkSurface& operator=(const VtkSurface&) = delete;
  PeerMesh run();
  struct State;
  State* state;
};

/// OpenVDB: ParticlesToLevelSet (spheres of radius `radius`, voxel `voxel`) then volumeToMesh at 0
/// (triangles and quads; a quad counts as two triangles), on `threads` threads (TBB).
PeerMesh openvdb_particle_surface(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z,
                                  float radius, float voxel, int threads);

}  // namespace kinema::bench
