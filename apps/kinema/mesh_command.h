// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// `kinema mesh PARTICLES.ply --radius R --out SURFACE.obj`: one frame of particles to a surface mesh.
#include <string>

#include <CLI/CLI.hpp>

namespace kinema::cli {

struct MeshOptions {
  std::string particles;  ///< a PLY point cloud (the frames `kinema run` writes)
  float radius = 0.0F;    ///< the particles' radius r, metres
  float voxel = 0.0F;     ///< 0: r
  float kernel_radius = 0.0F;  ///< 0: 4r
  std::string field = "zhu-bridson";
  float iso = 0.5F;
  float anisotropic_smoothing = 0.0F;
  int smooth = 0;         ///< Taubin smoothing iterations
  int threads = 1;
  std::string out;
};

CLI::App* add_mesh_command(CLI::App& app, MeshOptions& options);
/// Meshes the particles, writes the mesh, prints a JSON summary and returns 0; or prints an error and
/// returns 2 (nothing written).
int run_mesh_command(const MeshOptions& options);

}  // namespace kinema::cli
