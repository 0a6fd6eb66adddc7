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

/// How the studio draws a scene (the engine and the command line ignore it).
struct RenderHints {
  std::string blending = "normal";  ///< "normal" (alpha-blended, sorted back to front) or "additive".
  std::string sprite = "soft";      ///< "soft", "spark", "flake", "smoke" or "ball".
  bool springs = false;             ///< Draw the ropes' and cloths' springs as lines.
};

/// A scene: a system description plus how to run it.
struct Scene {
  std::string name;
  SystemDesc system;
  RenderHints render;
  float dt = 1.0F / 60.0F;  ///< Seconds per frame.
  int frames = 240;         ///< Frames `kinema run` writes unless told otherwise.
};

/// Reads a scene from JSON text; errors name the JSON path ("emitters[0].rate: expected ...").
/// Mesh files ({"obj": "name.obj"}) are read relative to the folder base (the scene file's folder).
Result<Scene> scene_from_json_text(std::string_view text, const std::string& base = "");
/// Reads a scene file; errors start with the file's path.
Result<Scene> read_scene_file(const std::string& path);

}  // namespace kinema::particles
