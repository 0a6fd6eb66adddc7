// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// `kinema sample` and `kinema convert`: key-frame animation from glTF files, Kinema clip files and BVH
// captures (mocap_command.h).
#include <string>

#include <CLI/CLI.hpp>

namespace kinema::cli {

struct SampleOptions {
  std::string file;  ///< .gltf, .glb, .bvh or .json (a Kinema clip)
  std::string at;    ///< times, "0,0.5,1"
  double fps = 0.0;  ///< or a rate: 0, 1/fps, ... up to the end, and the end itself
  std::string clip;  ///< only this animation (by name)
  std::string root_offset = "added";  ///< BVH: "added" (three.js) or "ignored"
  std::string frames;                 ///< BVH: frame numbers instead of times
};

struct ConvertOptions {
  std::string input;   ///< .json, .gltf, .glb or .bvh
  std::string output;  ///< .json, .gltf, .glb or .bvh
  std::string clip;    ///< which animation of a glTF file becomes the clip file
  double bake_fps = 60.0;
  std::string root_offset = "added";  ///< BVH input
  std::string order = "ZYX";          ///< BVH output: rotation channel order
  double fps = 0.0;                   ///< BVH output: frame rate (0: the input's, else 30)
  double scale = 1.0;                 ///< BVH input: lengths multiplied by this
  double filter = 0.0;                ///< BVH input: low-pass cutoff (Hz)
  bool in_place = false;              ///< BVH input: root motion out
  double loop = 0.0;                  ///< BVH input: the best loop at least this long (s)
  double loop_max = 0.0;              ///< and at most this long (0: any)
};

CLI::App* add_sample_command(CLI::App& app, SampleOptions& options);
CLI::App* add_convert_command(CLI::App& app, ConvertOptions& options);

/// Prints the samples as JSON on stdout and returns 0, or an error on stderr and returns 2.
int run_sample_command(const SampleOptions& options);
/// Converts between clip files and glTF; returns 0, or 2 with an error on stderr.
int run_convert_command(const ConvertOptions& options);

}  // namespace kinema::cli
