// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// BVH motion capture on the command line: `kinema sample FILE.bvh` and the BVH cases of
// `kinema convert` (.bvh to .gltf/.glb or .bvh, and .gltf/.glb to .bvh), and `kinema retarget`.
#include <string>

#include <CLI/CLI.hpp>

namespace kinema::cli {

struct BvhSampleOptions {
  std::string file;
  std::string at;
  double fps = 0.0;
  std::string frames;                 ///< or frame numbers, "0,10,2751": their times f x Frame Time
  std::string root_offset = "added";  ///< "added" (three.js) or "ignored"
};

struct BvhConvertOptions {
  std::string input;
  std::string output;
  std::string clip;                   ///< glTF input: which animation
  std::string root_offset = "added";  ///< BVH input
  std::string order = "ZYX";          ///< BVH output: rotation channel order
  double fps = 0.0;                   ///< BVH output: frames a second (0: the input's, else 30)
  double scale = 1.0;                 ///< BVH input: multiplies lengths (CMU's units to metres: 0.056444)
  double bake_fps = 60.0;             ///< glTF output
  double filter = 0.0;                ///< BVH input: low-pass cutoff in Hz (0: none)
  bool in_place = false;              ///< BVH input: the hips' travel taken out
  double loop = 0.0;                  ///< BVH input: cut to the best loop at least this long (s; 0: none)
  double loop_max = 0.0;              ///< and at most this long (0: any)
};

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

/// Prints {"file", "frames", "frame_time", "times", "joints": [{"name", "parent", "positions",
/// "rotations"}]} (world space) and returns 0, or an error on stderr and 2.
int run_bvh_sample(const BvhSampleOptions& options);
/// Converts; returns 0, or 2 with an error on stderr (nothing written).
int run_bvh_convert(const BvhConvertOptions& options);

}  // namespace kinema::cli
