// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// `kinema pose`: a glTF character's joints and skinned vertices at times.
// `kinema ik`: one IK solve of a chain file towards a target.
#include <string>
#include <vector>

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

struct IkOptions {
  std::string file;         ///< a kinema-ik-chain JSON file
  std::vector<std::string> targets;  ///< "x,y,z", one per end effector
  std::string orientation;  ///< "x,y,z,w", optional
  std::string solver = "fabrik";
  double tolerance = 1e-3;
  int max_iterations = 100;
};

CLI::App* add_ik_command(CLI::App& app, IkOptions& options);
/// Prints the solve as JSON on stdout and returns 0 (reached or not), or an error on stderr and returns 2.
int run_ik_command(const IkOptions& options);

}  // namespace kinema::cli
