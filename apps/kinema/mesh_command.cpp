// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "mesh_command.h"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinema/core/task.h"
#include "kinema/core/triangle_mesh.h"
#include "kinema/surface/mesh_io.h"
#include "kinema/surface/particle_surface.h"

namespace kinema::cli {

CLI::App* add_mesh_command(CLI::App& app, MeshOptions& o) {
  CLI::App* cmd = app.add_subcommand("mesh", "Mesh one frame of particles (a PLY point cloud) as a liquid's surface");
  cmd->footer(
      "Samples a scalar field of the particles on a lattice near them (Zhu and Bridson 2005 by default, the SPH\n"
      "colour field, or Yu and Turk's 2013 anisotropic kernels) and extracts its surface by marching cubes:\n"
      "closed, welded, normals from the field's gradient. Writes SURFACE.obj or SURFACE.ply (binary, with normals) atomically and prints a JSON summary\n"
      "{\"particles\", \"vertices\", \"triangles\", \"area\", \"volume\", \"seconds\", ...}. Bad input gets an\n"
      "error naming the file or option, exit status 2, and nothing written.");
  cmd->add_option("particles", o.particles, "a PLY file of points (x, y, z), such as a frame of `kinema run`")->required();
  cmd->add_option("--radius", o.radius, "the particles' radius r, metres")->required();
  cmd->add_option("--voxel", o.voxel, "the lattice spacing, metres (default: r)");
  cmd->add_option("--kernel-radius", o.kernel_radius, "the field's kernel radius, metres (default: 4r)");
  cmd->add_option("--field", o.field, "zhu-bridson (default), colour or anisotropic");
  cmd->add_option("--iso", o.iso, "the colour fields' level (colour, anisotropic), 0 .. 1 (default 0.5)");
  cmd->add_option("--anisotropic-smoothing", o.anisotropic_smoothing,
                  "anisotropic: how far each kernel's centre moves to its neighbours' mean, 0 (default: keeps the volume) .. 1");
  cmd->add_option("--smooth", o.smooth, "Taubin smoothing iterations, 0 (default) .. 100");
  cmd->add_option("--threads", o.threads, "threads (default 1; 0: one per hardware thread)");
  cmd->add_option("--out", o.out, "the surface file, .obj or .ply")->required();
  return cmd;
}

int run_mesh_command(const MeshOptions& o) {
  const auto error = [](const std::string& m) {
    std::cerr << "kinema mesh: " << m << "\n";
    return 2;
  };
  surface::ParticleSurfaceDesc d;
  if (!surface::field_kind_from_string(o.field, d.field)) {
    return error("--field: expected zhu-bridson, colour or anisotropic, found \"" + o.field + "\"");
  }
  if (!(o.anisotropic_smoothing >= 0.0F && o.anisotropic_smoothing <= 1.0F)) return error("--anisotropic-smoothing: expected 0 .. 1");
  if (o.threads < 0 || o.threads > 256) return error("--threads: expected 0 (one per hardware thread) to 256");
  if (auto format = surface::mesh_format_for(o.out); !format) return error("--out: " + format.error().message);
  d.particle_radius = o.radius;
  d.voxel = o.voxel;
  d.kernel_radius = o.kernel_radius;
  d.iso = o.iso;
  d.anisotropic_smoothing = o.anisotropic_smoothing;
  d.smoothing_iterations = o.smooth;
  if (o.smooth < 0 || o.smooth > 100) return error("--smooth: expected 0 .. 100 iterations");
  const auto points = read_ply_points_file(o.particles);
  if (!points) return error(points.error().message);
  const auto start = std::chrono::steady_clock::now();
  std::vector<float> x(points->size()), y(points->size()), z(points->size());
  for (std::size_t i = 0; i < points->size(); ++i) {
    x[i] = (*points)[i].x;
    y[i] = (*points)[i].y;
    z[i] = (*points)[i].z;
  }
  TaskSystem tasks(o.threads == 0 ? TaskSystem::hardware_threads() : o.threads);
  surface::ParticleSurfaceStats stats;
  const auto mesh = surface::particle_surface(x, y, z, d, &tasks, &stats);
  if (!mesh) return error(o.particles + ": " + mesh.error().message);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (auto ok = surface::write_mesh(o.out, *mesh); !ok) return error(ok.error().message);
  nlohmann::ordered_json summary;
  summary["particles"] = points->size();
  summary["field"] = surface::to_string(d.field);
  summary["voxel"] = d.voxel > 0.0F ? d.voxel : d.particle_radius;
  summary["blocks"] = stats.blocks;
  summary["surfaceBlocks"] = stats.surface_blocks;
  summary["heldBlocks"] = stats.peak_held_blocks;  // the most blocks' field values held at once
  summary["vertices"] = mesh->positions.size();
  summary["triangles"] = mesh->triangles.size();
  summary["area"] = mesh->area();
  summary["volume"] = mesh->volume();
  summary["seconds"] = seconds;
  summary["out"] = o.out;
  std::cout << summary.dump() << "\n";
  return 0;
}

}  // namespace kinema::cli
