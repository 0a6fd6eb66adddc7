// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the particles module for the studio. A ParticleWorld runs one scene (Kinema's
// particle scene JSON); its columns come back as Float32Array views over the store's own memory
// (capacity() floats each, the live particles first), so a page draws them without copying. The
// store never reallocates, but other wasm allocations can grow memory: ask for the views again
// after a load, and read them each frame.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <string>

#include "kinema/particles/scene_json.h"
#include "kinema/particles/system.h"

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
  /// A column by name ("position_x", "velocity_y", "color_r", "size", ...): a view of capacity() floats.
  emscripten::val column(const std::string& name) const {
    const int index = system_.store().find_column(name);
    if (index < 0) return emscripten::val::null();
    const float* data = system_.store().column_data(static_cast<std::size_t>(index));
    return emscripten::val(emscripten::typed_memory_view(system_.store().capacity(), data));
  }

 private:
  Scene scene_;
  ParticleSystem system_;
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
      .function("column", &ParticleWorld::column);
}

}  // namespace kinema::web
