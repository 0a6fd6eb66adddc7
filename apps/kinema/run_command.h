// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// `kinema run SCENE`: runs a particle scene and writes a file per frame.
#include <string>

#include <CLI/CLI.hpp>

namespace kinema::cli {

struct RunOptions {
  std::string scene;
  int frames = 0;            ///< 0: the scene's own count
  std::string out;           ///< folder for the frames; none: nothing written
  std::string format = "ply";
  int threads = -1;          ///< -1: the scene's own; 0: one per hardware thread
};

CLI::App* add_run_command(CLI::App& app, RunOptions& options);
/// Runs the scene, prints a JSON summary and returns 0; or prints an error and returns 2.
int run_run_command(const RunOptions& options);

}  // namespace kinema::cli
