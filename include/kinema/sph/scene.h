// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Fluid scenes as JSON files (scenes/fluid-*.json, "format": "kinema-fluid"; the files the command
// line, the tests and the studio open; documented in docs/sph.md), their run frame by frame, and a
// frame of fluid as a file: binary PLY (Blender, ParaView, MeshLab) or legacy VTK (ParaView).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/core/result.h"
#include "kinema/core/triangle_mesh.h"
#include "kinema/sph/fluid.h"

namespace kinema::sph {

/// A block of fluid on the rest lattice (Fluid::add_block).
struct FluidBlock {
  glm::vec3 min{0.0F}, max{0.0F}, velocity{0.0F};
};

/// A source that pours fluid: a disc of the rest lattice across `velocity`'s direction, emitted one
/// layer each time the last one has moved a rest spacing away, from `start` to `stop` seconds.
struct FluidInlet {
  glm::vec3 centre{0.0F};
  float radius = 0.02F;
  glm::vec3 velocity{0.0F, -1.0F, 0.0F};
  float start = 0.0F, stop = 1.0e9F;
};

struct FluidBoundary {
  TriangleMesh mesh;
  BoundaryDesc desc;
};

struct FluidScene {
  std::string name, description;
  FluidDesc fluid;
  std::vector<FluidBoundary> boundaries;
  std::vector<FluidBlock> blocks;
  std::vector<FluidInlet> inlets;
  float fps = 60.0F;  ///< Frames per simulated second.
  int frames = 120;   ///< Frames `kinema run` writes unless told otherwise.
  /// The scene's "surface" object as JSON text (empty: none): how `kinema run` meshes every frame,
  /// read by kinema::surface::surface_output_from_json (docs/surface.md).
  std::string surface_json;
};

/// Reads a scene from JSON text; errors name the JSON path. Mesh files are relative to base.
Result<FluidScene> fluid_scene_from_json_text(std::string_view text, const std::string& base = "");
/// Reads a scene file; errors start with the file's path.
Result<FluidScene> read_fluid_scene_file(const std::string& path);

/// A scene running: the fluid with its boundaries and blocks, and the inlets fed every frame.
class FluidRun {
 public:
  /// Builds the world; `left_out` counts fluid placed inside a solid (removed, with a warning).
  static Result<FluidRun> create(const FluidScene& scene);
  /// Advances one frame (1 / fps seconds), feeding the inlets.
  Status frame();
  /// Advances one CFL time step, then feeds the inlets up to the new time (the studio's real-time
  /// loop, one step per drawn frame); frame() afterwards goes on to the next frame's end.
  Status step();
  [[nodiscard]] const Fluid& fluid() const noexcept { return fluid_; }
  [[nodiscard]] Fluid& fluid() noexcept { return fluid_; }
  [[nodiscard]] std::uint32_t left_out() const noexcept { return left_out_; }
  [[nodiscard]] int frames_done() const noexcept { return frames_; }

 private:
  FluidRun(FluidScene scene, Fluid fluid) : scene_(std::move(scene)), fluid_(std::move(fluid)) {}
  Status feed(double from, double until);
  FluidScene scene_;
  Fluid fluid_;
  std::vector<double> emitted_;  // per inlet: the distance its layers have travelled, m
  double fed_ = 0.0;             // the inlets have poured up to this time, s
  std::uint32_t left_out_ = 0;
  int frames_ = 0;
};

/// The front of a surge running along +x over a floor: among the particles less than `below` above
/// `floor`, sorted by x from `wall`, the last one before the first gap wider than `gap`, as a distance
/// from `wall` (a drop sprayed ahead does not count). The dam break's Z* is (front + r) / a.
[[nodiscard]] float surge_front(const Fluid& fluid, float wall, float floor, float below, float gap);

enum class FluidFrameFormat { Ply, Vtk };

/// A frame as file contents: binary little-endian PLY with float x y z, vx vy vz, density, pressure
/// per particle; or legacy VTK (binary, big-endian as that format requires) polydata with the
/// points as vertices and velocity, density and pressure as point data.
std::string fluid_frame_bytes(const Fluid& fluid, FluidFrameFormat format);
/// Writes a frame atomically (a temporary file renamed into place).
Status write_fluid_frame(const std::string& path, const Fluid& fluid, FluidFrameFormat format);

}  // namespace kinema::sph
