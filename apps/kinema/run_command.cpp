// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "run_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "kinema/particles/frame_io.h"
#include "kinema/particles/scene_json.h"

namespace kinema::cli {

CLI::App* add_run_command(CLI::App& app, RunOptions& o) {
  CLI::App* cmd = app.add_subcommand("run", "Run a particle scene (scenes/*.json) and write a file per frame");
  cmd->footer(
      "Writes DIR/frame_00000.ply (binary PLY: x y z, vx vy vz, sRGB colour and alpha, size) or .csv per\n"
      "frame with --out DIR, and prints a JSON summary {\"scene\", \"frames\", \"particles\", \"maxParticles\",\n"
      "\"seconds\", ...}. A progress bar goes to stderr when it is a terminal. A bad scene gets an error\n"
      "naming the JSON path of the bad field, exit status 2, and nothing written; a simulation that blows\n"
      "up stops with the step and the particle named (status 3), keeping the frames already written.");
  cmd->add_option("scene", o.scene, "a particle scene JSON file")->required();
  cmd->add_option("--frames", o.frames, "frames to run (default: the scene's)");
  cmd->add_option("--out", o.out, "folder for the frame files");
  cmd->add_option("--format", o.format, "ply (default) or csv");
  cmd->add_option("--threads", o.threads, "threads for each step (default: the scene's; 0: one per hardware thread)");
  return cmd;
}

int run_run_command(const RunOptions& o) {
  const auto error = [](const std::string& m, int code = 2) {
    std::cerr << "kinema run: " << m << "\n";
    return code;
  };
  if (o.format != "ply" && o.format != "csv") return error("--format: expected ply or csv, found \"" + o.format + "\"");
  if (o.frames < 0 || o.frames > 10'000'000) return error("--frames: expected 1 to 10000000");
  auto scene = particles::read_scene_file(o.scene);
  if (!scene) return error(scene.error().message);
  if (o.threads < -1 || o.threads > 256) return error("--threads: expected 0 (one per hardware thread) to 256");
  const int frames = o.frames > 0 ? o.frames : scene->frames;
  if (o.threads >= 0) scene->system.threads = o.threads;
  auto system = particles::ParticleSystem::create(scene->system);
  if (!system) return error(o.scene + ": " + system.error().message);
  if (!o.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec || !std::filesystem::is_directory(o.out)) return error("--out: cannot make the folder " + o.out);
  }
  const auto format = o.format == "csv" ? particles::FrameFormat::Csv : particles::FrameFormat::Ply;
  const bool bar = isatty(STDERR_FILENO) != 0;
  std::size_t most = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    if (auto ok = system->step(scene->dt); !ok) {
      if (bar) std::cerr << "\n";
      return error(o.scene + ": " + ok.error().message, 3);
    }
    most = std::max(most, system->store().size());
    if (!o.out.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%05d.%s", f, o.format.c_str());
      if (auto ok = particles::write_frame((std::filesystem::path(o.out) / name).string(), system->store(), format); !ok) {
        return error(ok.error().message);
      }
    }
    if (bar && (f % 4 == 0 || f + 1 == frames)) {
      const int width = 40, done = (f + 1) * width / frames;
      std::cerr << "\r[" << std::string(static_cast<std::size_t>(done), '#') << std::string(static_cast<std::size_t>(width - done), '.')
                << "] " << (f + 1) << "/" << frames << " frames, " << system->store().size() << " particles" << std::flush;
    }
  }
  if (bar) std::cerr << "\n";
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::ordered_json summary;
  summary["scene"] = scene->name;
  summary["frames"] = frames;
  summary["simulatedSeconds"] = static_cast<double>(frames) * scene->dt;
  summary["particles"] = system->store().size();
  summary["maxParticles"] = most;
  summary["seconds"] = seconds;
  if (!o.out.empty()) {
    summary["out"] = o.out;
    summary["format"] = o.format;
  }
  std::cout << summary.dump() << "\n";
  return 0;
}

}  // namespace kinema::cli
