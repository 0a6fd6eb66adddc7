// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// BVH motion capture on the command line: `kinema sample FILE.bvh` and the BVH cases of
// `kinema convert` (.bvh to .gltf/.glb or .bvh, and .gltf/.glb to .bvh), `kinema retarget`, and
// `kinema walk` (the procedural walk as a BVH file).
#include <string>

#include <CLI/CLI.hpp>

#include "anim_command.h"

namespace kinema::cli {

struct RetargetOptions {
  std::string capture;     ///< .bvh
  std::string character;   ///< .gltf or .glb with a skin
  std::string output;      ///< .gltf or .glb
  std::string map;         ///< the character's bone map (kinema-bone-map JSON); empty: guessed
  std::string source_map;  ///< the capture's: cmu, mixamo, vrm or a file; empty: guessed
  std::string save_map;    ///< write the character's map here (to edit)
  double fps = 30.0;
  double scale = 1.0;      ///< capture lengths multiplied first
  std::string root_offset = "added";
  bool in_place = false;
  bool no_limb_ik = false;
  double filter = 0.0;     ///< low-pass cutoff in Hz (0: none)
  bool fix_feet = false;   ///< hold planted feet still
};

CLI::App* add_retarget_command(CLI::App& app, RetargetOptions& options);
/// Writes the character with the capture retargeted onto it as its animation; 0, or 2 with an error
/// on stderr and nothing written.
int run_retarget_command(const RetargetOptions& options);

struct WalkOptions {
  std::string output;  ///< .bvh
  double speed = 1.0, cycle = 1.0, duty = 0.6, seconds = 4.0, fps = 60.0, step_height = 0.08;
};

CLI::App* add_walk_command(CLI::App& app, WalkOptions& options);
/// Writes the procedural walk (mocap::procedural_walk) as BVH; 0, or 2 with an error on stderr.
int run_walk_command(const WalkOptions& options);

/// Prints {"file", "frames", "frame_time", "times", "joints": [{"name", "parent", "positions",
/// "rotations"}]} (world space) and returns 0, or an error on stderr and 2.
int run_bvh_sample(const SampleOptions& options);
/// Converts; returns 0, or 2 with an error on stderr (nothing written).
int run_bvh_convert(const ConvertOptions& options);

}  // namespace kinema::cli
