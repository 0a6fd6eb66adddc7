// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the particles module for the studio. A ParticleWorld runs one scene (Kinema's
// particle scene JSON); its columns come back as Float32Array views over the store's own memory
// (capacity() floats each, the live particles first), so a page draws them without copying. The
// store never reallocates, but other wasm allocations can grow memory: ask for the views again
// after a load, and read them each frame.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cstdint>
#include <string>
#include <vector>

#include "kinema/particles/scene_json.h"
#include "kinema/particles/system.h"
#include "store_view.h"

namespace kinema::web {
namespace {

using namespace kinema::particles;

class ParticleWorld {
 public:
  /// Reads a scene and starts it: '' or the error (the previous scene stays).
  std::string load(const std::string& json) {
    auto scene = scene_from_json_text(json);
    if (!scene) return scene.error().message;
    auto system = ParticleSystem::create(scene->system);
    if (!system) return system.error().message;
    scene_ = std::move(*scene);
    system_ = std::move(*system);
    lines_.clear();
    for (const Spring& sp : system_.springs().springs) {
      lines_.push_back(sp.a);
      lines_.push_back(sp.b);
    }
    return "";
  }
  /// Advances by dt seconds (the scene's dt when dt <= 0): '' or the blow-up message.
  std::string step(double dt) {
    auto ok = system_.step(dt > 0.0 ? static_cast<float>(dt) : scene_.dt);
    return ok ? "" : ok.error().message;
  }
  int size() const { return static_cast<int>(system_.store().size()); }
  int capacity() const { return static_cast<int>(system_.store().capacity()); }
  double time() const { return system_.time(); }
  double dt() const { return scene_.dt; }
  std::string name() const { return scene_.name; }
  /// The scene's drawing hints: {"blending", "sprite", "springs"} as JSON.
  std::string render() const {
    return std::string("{\"blending\":\"") + scene_.render.blending + "\",\"sprite\":\"" + scene_.render.sprite +
           "\",\"springs\":" + (scene_.render.springs ? "true" : "false") + "}";
  }
  /// The springs as pairs of particle indices (a line-segment index buffer), a view valid until the next load.
  emscripten::val springs() const { return emscripten::val(emscripten::typed_memory_view(lines_.size(), lines_.data())); }
  /// The live particles' indices from far to near along the view (for alpha blending): a view valid until the next call.
  emscripten::val depthOrder(double ex, double ey, double ez, double fx, double fy, double fz) {
    system_.depth_order({static_cast<float>(ex), static_cast<float>(ey), static_cast<float>(ez)},
                        {static_cast<float>(fx), static_cast<float>(fy), static_cast<float>(fz)}, order_);
    return emscripten::val(emscripten::typed_memory_view(order_.size(), order_.data()));
  }
  /// Moves particle i (a pinned cloth corner, say) to (x, y, z) at rest; false when there is no such particle.
  bool place(int i, double x, double y, double z) {
    if (i < 0 || static_cast<std::size_t>(i) >= system_.store().size()) return false;
    auto& st = system_.store();
    st.column(Column::PositionX)[static_cast<std::size_t>(i)] = static_cast<float>(x);
    st.column(Column::PositionY)[static_cast<std::size_t>(i)] = static_cast<float>(y);
    st.column(Column::PositionZ)[static_cast<std::size_t>(i)] = static_cast<float>(z);
    for (Column c : {Column::VelocityX, Column::VelocityY, Column::VelocityZ}) st.column(c)[static_cast<std::size_t>(i)] = 0.0F;
    return true;
  }
  /// The pinned particles' indices (ropes' and cloths' fixed points).
  emscripten::val pinned() const {
    const auto& p = system_.springs().pinned;
    return emscripten::val(emscripten::typed_memory_view(p.size(), p.data()));
  }
  /// A column by name ("position_x", "velocity_y", "color_r", "size", ...): a view of capacity() floats.
  emscripten::val column(const std::string& name) const { return store_column_view(system_.store(), name); }

 private:
  Scene scene_;
  ParticleSystem system_;
  std::vector<std::uint32_t> lines_, order_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_particles) {
  emscripten::class_<ParticleWorld>("ParticleWorld")
      .constructor<>()
      .function("load", &ParticleWorld::load)
      .function("step", &ParticleWorld::step)
      .function("size", &ParticleWorld::size)
      .function("capacity", &ParticleWorld::capacity)
      .function("time", &ParticleWorld::time)
      .function("dt", &ParticleWorld::dt)
      .function("name", &ParticleWorld::name)
      .function("column", &ParticleWorld::column)
      .function("render", &ParticleWorld::render)
      .function("springs", &ParticleWorld::springs)
      .function("depthOrder", &ParticleWorld::depthOrder)
      .function("place", &ParticleWorld::place)
      .function("pinned", &ParticleWorld::pinned);
}

}  // namespace kinema::web
