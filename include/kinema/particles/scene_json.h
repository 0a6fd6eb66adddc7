// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Particle scenes as JSON files (scenes/*.json; the same files the command line, the tests, the
// benchmarks and the studio open). The format is documented in docs/particles.md.
#include <string>
#include <string_view>

#include "kinema/core/result.h"
#include "kinema/particles/system.h"

namespace kinema::particles {

/// A scene: a system description plus how to run it.
struct Scene {
  std::string name;
  SystemDesc system;
  float dt = 1.0F / 60.0F;  ///< Seconds per frame.
  int frames = 240;         ///< Frames `kinema run` writes unless told otherwise.
};

/// Reads a scene from JSON text; errors name the JSON path ("emitters[0].rate: expected ...").
Result<Scene> scene_from_json_text(std::string_view text);
/// Reads a scene file; errors start with the file's path.
Result<Scene> read_scene_file(const std::string& path);

}  // namespace kinema::particles
