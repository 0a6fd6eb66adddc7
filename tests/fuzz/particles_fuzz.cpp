// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// libFuzzer over the particle and fluid readers: the first byte picks the reader (0 a particle scene
// in JSON, 1 a Wavefront OBJ mesh, 2 a PLY mesh, 3 a fluid scene), the rest is the file. A particle
// scene that reads cleanly is also created and stepped (when it is small enough to step quickly), and
// a mesh is gridded and queried, so that input that reads cleanly cannot crash the simulation either.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "kinema/core/triangle_mesh.h"
#include "kinema/particles/scene_json.h"
#include "kinema/sph/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const int reader = data[0] % 4;
  if (reader == 3) {
    (void)kinema::sph::fluid_scene_from_json_text(text);
  } else if (reader == 0) {
    auto scene = kinema::particles::scene_from_json_text(text);
    if (!scene) return 0;
    auto& d = scene->system;
    // Keep a run short: few particles, few substeps, one thread.
    if (d.capacity > 4096 || d.substeps > 8) return 0;
    d.threads = 1;
    for (auto& e : d.emitters) {
      for (auto& b : e.bursts) b.count = b.count > 4096 ? 4096 : b.count;
    }
    auto system = kinema::particles::ParticleSystem::create(d);
    if (!system) return 0;
    for (int k = 0; k < 4; ++k) {
      if (!system->step(scene->dt)) break;
    }
  } else {
    auto mesh = reader == 1 ? kinema::obj_from_text(text, "fuzz.obj") : kinema::ply_from_bytes(text, "fuzz.ply");
    if (!mesh) return 0;
    (void)mesh->area();
    auto grid = kinema::TriangleGrid::build(*mesh);
    if (grid) {
      (void)grid->first_hit({-1.0F, -1.0F, -1.0F}, {1.0F, 1.0F, 1.0F});
      (void)grid->first_hit({0.5F, 10.0F, 0.25F}, {0.5F, -10.0F, 0.25F});
    }
    (void)kinema::SurfaceSampler::build(*mesh);
  }
  return 0;
}
