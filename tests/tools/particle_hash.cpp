// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Runs each particle scene given on the command line for 120 frames and prints its name and a hash
// of every column's bits: the native and the wasm build run this same program, and the lines must be
// equal (the same particles bit for bit: -ffp-contract=off, PCG32, no libm in the per-particle math).
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "kinema/particles/scene_json.h"

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    auto scene = kinema::particles::read_scene_file(argv[a]);
    if (!scene) {
      std::fprintf(stderr, "%s\n", scene.error().message.c_str());
      return 2;
    }
    auto system = kinema::particles::ParticleSystem::create(scene->system);
    if (!system) {
      std::fprintf(stderr, "%s\n", system.error().message.c_str());
      return 2;
    }
    for (int f = 0; f < 120; ++f) {
      if (auto ok = system->step(scene->dt); !ok) {
        std::fprintf(stderr, "%s\n", ok.error().message.c_str());
        return 3;
      }
    }
    // FNV-1a over the bits of every column of the live particles.
    std::uint64_t h = 0xcbf29ce484222325ULL;
    const auto& store = system->store();
    for (std::size_t c = 0; c < store.column_count(); ++c) {
      for (float v : store.column(c)) {
        std::uint32_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        for (int k = 0; k < 4; ++k) {
          h ^= (bits >> (8 * k)) & 0xFFU;
          h *= 0x100000001b3ULL;
        }
      }
    }
    std::printf("%s %zu %016" PRIx64 "\n", scene->name.c_str(), store.size(), h);
  }
  return 0;
}
