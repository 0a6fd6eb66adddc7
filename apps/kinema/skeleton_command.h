// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// `kinema pose`: a glTF character's joints and skinned vertices at times.
#include <string>

#include <CLI/CLI.hpp>

namespace kinema::cli {

struct PoseOptions {
  std::string file;           ///< .gltf or .glb
  std::string clip;           ///< the animation (by name); the first by default
  std::string at;             ///< times, "0,0.5,1"
  double fps = 0.0;           ///< or a rate: 0, 1/fps, ... up to the clip's duration
  int every = 1;              ///< every K-th vertex
  std::string method = "linear";  ///< linear or dual-quaternion
  std::string loop = "repeat";    ///< repeat (three.js's default) or clamp
};

CLI::App* add_pose_command(CLI::App& app, PoseOptions& options);
/// Prints the poses as JSON on stdout and returns 0, or an error on stderr and returns 2.
int run_pose_command(const PoseOptions& options);

}  // namespace kinema::cli
