// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the SPH module for the studio. A FluidWorld runs one fluid scene (Kinema's
// "kinema-fluid" JSON, as kinema run reads it); positions, velocities, density and pressure come
// back as Float32Array views over the fluid's own columns (capacity() floats each, the live
// particles first), so the page draws them without copying. Ask for the views again after every
// step: the Z-order sort permutes the columns by swapping their buffers, and allocations can grow
// wasm memory (which detaches old views). The fluid's surface mesh comes back the same way.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinema/core/task.h"
#include "kinema/core/triangle_mesh.h"
#include "store_view.h"
#include "kinema/sph/scene.h"
#include "kinema/surface/particle_surface.h"

namespace kinema::web {
namespace {

using namespace kinema::sph;
using kinema::particles::Column;

/// A PLY file's bytes as the scene format's inline mesh, {"vertices": [...], "triangles": [...]},
/// or {"error": message}: the studio has no file system, so it reads a scene's mesh files itself
/// and puts them inline.
std::string ply_mesh_json(const std::string& bytes, const std::string& name) {
  auto mesh = ply_from_bytes(bytes, name);
  if (!mesh) return nlohmann::json{{"error", mesh.error().message}}.dump();
  nlohmann::json v = nlohmann::json::array(), t = nlohmann::json::array();
  for (const auto& p : mesh->positions) v.push_back({p.x, p.y, p.z});
  for (const auto& tri : mesh->triangles) t.push_back({tri[0], tri[1], tri[2]});
  return nlohmann::json{{"vertices", v}, {"triangles", t}}.dump();
}

#ifdef __EMSCRIPTEN_PTHREADS__
/// The threaded module's task systems, one per thread count, shared by every world and kept when a
/// world is replaced: ending a thread means joining it, which the page's thread must not block on.
/// At most 4 threads, the caller's and the 3 workers the module starts with (-sPTHREAD_POOL_SIZE=3):
/// a thread started later needs the browser's event loop to load its worker.
kinema::TaskSystem* shared_tasks(int threads) {
  static std::unique_ptr<kinema::TaskSystem> by_count[5];
  threads = std::min(threads, 4);
  if (threads <= 1) return nullptr;
  auto& tasks = by_count[threads];
  if (!tasks) tasks = std::make_unique<kinema::TaskSystem>(threads);
  return tasks.get();
}
#endif

class FluidWorld {
 public:
  /// Reads a scene and starts it: '' or the error (the previous scene stays).
  std::string load(const std::string& json) {
    auto scene = fluid_scene_from_json_text(json);
    if (!scene) return scene.error().message;
#ifdef __EMSCRIPTEN_PTHREADS__
    scene->fluid.tasks = shared_tasks(scene->fluid.threads);
#endif
    auto run = FluidRun::create(*scene);
    if (!run) return run.error().message;
    scene_ = std::move(*scene);
    run_.emplace(std::move(*run));
    return "";
  }
  /// One frame of the scene (1 / fps seconds in CFL steps, the inlets fed): '' or the blow-up message.
  std::string frame() {
    if (!run_) return "no scene";
    auto ok = run_->frame();
    return ok ? "" : ok.error().message;
  }
  /// One time step of the CFL condition's length, the inlets fed up to its end (the studio's loop).
  std::string step() {
    if (!run_) return "no scene";
    auto ok = run_->step();
    return ok ? "" : ok.error().message;
  }
  /// The mouse: particles within `radius` of (x, y, z) accelerate away at `strength` m/s^2 (negative:
  /// towards it) and are dragged towards the velocity (vx, vy, vz) at `rate` per second; 0 and 0 let go.
  void push(double x, double y, double z, double radius, double strength, double vx, double vy, double vz, double rate) {
    const auto f = [](double v) { return static_cast<float>(v); };
    if (run_) run_->fluid().set_push({f(x), f(y), f(z)}, f(radius), f(strength), {f(vx), f(vy), f(vz)}, f(rate));
  }
  int size() const { return run_ ? static_cast<int>(run_->fluid().size()) : 0; }
  /// The threads the fluid's loops run on (1 in the single-threaded module, whatever was asked).
  int threads() const {
    if (!run_) return 0;
    const FluidDesc& d = run_->fluid().desc();
    return d.tasks != nullptr ? d.tasks->thread_count() : std::min(d.threads, kinema::TaskSystem::hardware_threads());
  }
  int capacity() const { return run_ ? static_cast<int>(run_->fluid().store().capacity()) : 0; }
  int leftOut() const { return run_ ? static_cast<int>(run_->left_out()) : 0; }
  double radius() const { return scene_.fluid.particle_radius; }
  double fps() const { return scene_.fps; }
  double restDensity() const { return scene_.fluid.rest_density; }
  std::string name() const { return scene_.name; }
  /// The last step's length and the simulated time, s (stats() without the JSON, for every frame).
  double dt() const { return run_ ? run_->fluid().stats().dt : 0.0; }
  double time() const { return run_ ? run_->fluid().stats().time : 0.0; }
  /// The last step's numbers as JSON: time, steps, dt, pressureIterations, divergenceIterations,
  /// densityError, maxSpeed, neighbours.
  std::string stats() const {
    if (!run_) return "{}";
    const StepStats& s = run_->fluid().stats();
    return nlohmann::json{{"time", s.time},
                          {"steps", s.steps},
                          {"dt", s.dt},
                          {"pressureIterations", s.pressure_iterations},
                          {"divergenceIterations", s.divergence_iterations},
                          {"densityError", s.density_error},
                          {"maxSpeed", s.max_speed},
                          {"neighbours", s.neighbours}}
        .dump();
  }
  /// A column by name: position_x/y/z, velocity_x/y/z (m/s), density (kg/m^3), pressure (Pa); a view
  /// of capacity() floats, or null.
  emscripten::val column(const std::string& name) const {
    if (!run_) return emscripten::val::null();
    return store_column_view(run_->fluid().store(), name);  // density and pressure are store columns too
  }
  /// The boundary particles as x, y, z triples (a copy, for drawing the walls; valid until the next load).
  emscripten::val boundary() {
    wall_.clear();
    if (run_) {
      const Fluid& f = run_->fluid();
      for (std::size_t i = 0; i < f.boundary_x().size(); ++i) {
        wall_.push_back(f.boundary_x()[i]);
        wall_.push_back(f.boundary_y()[i]);
        wall_.push_back(f.boundary_z()[i]);
      }
    }
    return emscripten::val(emscripten::typed_memory_view(wall_.size(), wall_.data()));
  }
  /// Meshes the fluid's surface as it is now (docs/surface.md): voxel and kernel radius in metres (0:
  /// the defaults, r and 4r), field "zhu-bridson", "colour" or "anisotropic", Taubin smoothing iterations. The triangle count, or -1 with the
  /// error in surfaceError(); then surfacePositions(), surfaceNormals() (3 floats a vertex) and
  /// surfaceIndices() (3 a triangle) are views of the mesh until the next call.
  int surface(double voxel, double kernel_radius, const std::string& field, int smoothing) {
    surface_error_.clear();
    if (!run_) return 0;
    surface::ParticleSurfaceDesc d;
    d.particle_radius = scene_.fluid.particle_radius;
    d.voxel = static_cast<float>(voxel);
    d.kernel_radius = static_cast<float>(kernel_radius);
    d.smoothing_iterations = smoothing;
    if (!surface::field_kind_from_string(field, d.field)) {
      surface_error_ = "field: expected zhu-bridson, colour or anisotropic, found \"" + field + "\"";
      return -1;
    }
    const auto& st = run_->fluid().store();
    auto mesh = surface::particle_surface(st.column(Column::PositionX), st.column(Column::PositionY), st.column(Column::PositionZ), d,
                                          run_->fluid().desc().tasks);
    if (!mesh) {
      surface_error_ = mesh.error().message;
      return -1;
    }
    mesh_ = std::move(*mesh);
    return static_cast<int>(mesh_.triangles.size());
  }
  std::string surfaceError() const { return surface_error_; }
  emscripten::val surfacePositions() const { return float_view(mesh_.positions); }
  emscripten::val surfaceNormals() const { return float_view(mesh_.normals); }
  emscripten::val surfaceIndices() const {
    return emscripten::val(emscripten::typed_memory_view(mesh_.triangles.size() * 3, mesh_.triangles.empty() ? nullptr : mesh_.triangles[0].data()));
  }

 private:
  static emscripten::val float_view(const std::vector<glm::vec3>& v) {
    return emscripten::val(emscripten::typed_memory_view(v.size() * 3, v.empty() ? nullptr : &v[0].x));
  }
  FluidScene scene_;
  std::optional<FluidRun> run_;
  std::vector<float> wall_;
  surface::SurfaceMesh mesh_;
  std::string surface_error_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_sph) {
  emscripten::function("plyMeshJson", &ply_mesh_json);
  emscripten::class_<FluidWorld>("FluidWorld")
      .constructor<>()
      .function("load", &FluidWorld::load)
      .function("frame", &FluidWorld::frame)
      .function("step", &FluidWorld::step)
      .function("push", &FluidWorld::push)
      .function("size", &FluidWorld::size)
      .function("threads", &FluidWorld::threads)
      .function("capacity", &FluidWorld::capacity)
      .function("leftOut", &FluidWorld::leftOut)
      .function("radius", &FluidWorld::radius)
      .function("fps", &FluidWorld::fps)
      .function("restDensity", &FluidWorld::restDensity)
      .function("name", &FluidWorld::name)
      .function("dt", &FluidWorld::dt)
      .function("time", &FluidWorld::time)
      .function("stats", &FluidWorld::stats)
      .function("column", &FluidWorld::column)
      .function("boundary", &FluidWorld::boundary)
      .function("surface", &FluidWorld::surface)
      .function("surfaceError", &FluidWorld::surfaceError)
      .function("surfacePositions", &FluidWorld::surfacePositions)
      .function("surfaceNormals", &FluidWorld::surfaceNormals)
      .function("surfaceIndices", &FluidWorld::surfaceIndices);
}

}  // namespace kinema::web
