// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "run_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinema/core/task.h"
#include "kinema/particles/frame_io.h"
#include "kinema/particles/scene_json.h"
#include "kinema/sph/scene.h"
#include "kinema/surface/mesh_io.h"

namespace kinema::cli {

CLI::App* add_run_command(CLI::App& app, RunOptions& o) {
  CLI::App* cmd = app.add_subcommand("run", "Run a particle or fluid scene (scenes/*.json) and write a file per frame");
  cmd->footer(
      "Writes DIR/frame_00000.ply per frame with --out DIR: for a particle scene binary PLY (x y z, vx vy vz,\n"
      "sRGB colour and alpha, size) or .csv; for a fluid scene (\"format\": \"kinema-fluid\") binary PLY\n"
      "(x y z, vx vy vz, density, pressure) or legacy VTK for ParaView (--format vtk), and where the scene has\n"
      "a \"surface\" object also DIR/surface_00000.ply (or .obj), the fluid's surface mesh. Prints a JSON summary\n"
      "{\"scene\", \"frames\", \"particles\", \"seconds\", ...}. A progress bar goes to stderr when it is a\n"
      "terminal. A bad scene gets an error naming the JSON path of the bad field, exit status 2, and nothing\n"
      "written; a simulation that blows up stops with the step and the particle named (status 3), keeping\n"
      "the frames already written.");
  cmd->add_option("scene", o.scene, "a particle or fluid scene JSON file")->required();
  cmd->add_option("--frames", o.frames, "frames to run (default: the scene's)");
  cmd->add_option("--out", o.out, "folder for the frame files");
  cmd->add_option("--format", o.format, "ply (default), csv (particles) or vtk (fluids)");
  cmd->add_option("--threads", o.threads, "threads for each step (default: the scene's; 0: one per hardware thread)");
  return cmd;
}

namespace {

int fail_with(const std::string& m, int code = 2) {
  std::cerr << "kinema run: " << m << "\n";
  return code;
}

// The scene's "format" field, if the file is a JSON object that has one.
std::string scene_format(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("format") && j["format"].is_string() ? j["format"].get<std::string>() : "";
}

void progress(bool bar, int done_frames, int frames, std::size_t particles) {
  if (!bar || (done_frames % 4 != 0 && done_frames != frames)) return;
  const int width = 40, done = done_frames * width / frames;
  std::cerr << "\r[" << std::string(static_cast<std::size_t>(done), '#') << std::string(static_cast<std::size_t>(width - done), '.') << "] "
            << done_frames << "/" << frames << " frames, " << particles << " particles" << std::flush;
}

Status make_folder(const std::string& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) return fail("--out: cannot make the folder " + out);
  return {};
}

int run_fluid(const RunOptions& o) {
  if (o.format != "ply" && o.format != "vtk") return fail_with("--format: expected ply or vtk for a fluid scene, found \"" + o.format + "\"");
  auto scene = sph::read_fluid_scene_file(o.scene);
  if (!scene) return fail_with(scene.error().message);
  if (o.threads < -1 || o.threads > 256) return fail_with("--threads: expected 0 (one per hardware thread) to 256");
  if (o.threads >= 0) scene->fluid.threads = o.threads == 0 ? static_cast<int>(std::max(1U, std::thread::hardware_concurrency())) : o.threads;
  const int frames = o.frames > 0 ? o.frames : scene->frames;
  auto run = sph::FluidRun::create(*scene);
  if (!run) return fail_with(o.scene + ": " + run.error().message);
  if (run->left_out() > 0) {
    std::cerr << "kinema run: warning: " << run->left_out() << " fluid particles were placed inside a solid and left out\n";
  }
  // A scene's "surface" asks for a mesh of the fluid beside every frame (docs/surface.md); checked
  // before anything is written.
  std::optional<surface::SurfaceOutput> surface_out;
  if (!scene->surface_json.empty()) {
    auto so = surface::surface_output_from_json(scene->surface_json, scene->fluid.particle_radius);
    if (!so) return fail_with(o.scene + ": " + so.error().message);
    const std::vector<float> none;
    if (auto ok = surface::particle_surface(none, none, none, so->desc); !ok) return fail_with(o.scene + ": surface: " + ok.error().message);
    surface_out = *so;
  }
  std::optional<TaskSystem> mesh_tasks;  // threads for the meshes, only when the scene asks for them
  if (surface_out) mesh_tasks.emplace(std::max(1, scene->fluid.threads));
  double surface_seconds = 0.0, surface_triangles = 0.0;
  if (!o.out.empty()) {
    if (auto ok = make_folder(o.out); !ok) return fail_with(ok.error().message);
  }
  const auto format = o.format == "vtk" ? sph::FluidFrameFormat::Vtk : sph::FluidFrameFormat::Ply;
  const bool bar = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  double error_sum = 0.0, iterations = 0.0, div_iterations = 0.0;
  float error_max = 0.0F;
  std::uint64_t last_steps = 0;
  for (int f = 0; f < frames; ++f) {
    if (auto ok = run->frame(); !ok) {
      if (bar) std::cerr << "\n";
      return fail_with(o.scene + ": frame " + std::to_string(f) + ": " + ok.error().message, 3);
    }
    const sph::StepStats& s = run->fluid().stats();
    error_sum += s.density_error;
    error_max = std::max(error_max, s.density_error);
    iterations += s.pressure_iterations;
    div_iterations += s.divergence_iterations;
    last_steps = s.steps;
    if (!o.out.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%05d.%s", f, o.format.c_str());
      if (auto ok = sph::write_fluid_frame((std::filesystem::path(o.out) / name).string(), run->fluid(), format); !ok) {
        return fail_with(ok.error().message);
      }
      if (surface_out) {
        const auto mesh_start = std::chrono::steady_clock::now();
        const auto& st = run->fluid().store();
        auto mesh = surface::particle_surface(st.column(particles::Column::PositionX), st.column(particles::Column::PositionY),
                                              st.column(particles::Column::PositionZ), surface_out->desc, &*mesh_tasks);
        if (!mesh) return fail_with(o.scene + ": frame " + std::to_string(f) + ": surface: " + mesh.error().message, 3);
        surface_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - mesh_start).count();
        surface_triangles += static_cast<double>(mesh->triangles.size());
        std::snprintf(name, sizeof name, "surface_%05d.%s", f, surface_out->format == surface::MeshFormat::Obj ? "obj" : "ply");
        if (auto ok = surface::write_mesh((std::filesystem::path(o.out) / name).string(), *mesh); !ok) return fail_with(ok.error().message);
      }
    }
    progress(bar, f + 1, frames, run->fluid().size());
  }
  if (bar) std::cerr << "\n";
  const sph::FluidDesc& d = run->fluid().desc();
  nlohmann::ordered_json summary;
  summary["scene"] = scene->name;
  summary["frames"] = frames;
  summary["simulatedSeconds"] = run->fluid().stats().time;
  summary["particles"] = run->fluid().size();
  summary["leftOut"] = run->left_out();
  summary["solver"] = sph::to_string(d.solver);
  summary["steps"] = last_steps;
  summary["meanDensityError"] = error_sum / std::max(frames, 1);
  summary["maxDensityError"] = error_max;
  summary["meanPressureIterations"] = iterations / std::max(frames, 1);
  summary["meanDivergenceIterations"] = div_iterations / std::max(frames, 1);
  summary["collisions"] = run->fluid().stats().collisions;
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.out.empty()) {
    summary["out"] = o.out;
    summary["format"] = o.format;
    if (surface_out) {
      summary["surfaceFormat"] = surface_out->format == surface::MeshFormat::Obj ? "obj" : "ply";
      summary["meanSurfaceTriangles"] = surface_triangles / std::max(frames, 1);
      summary["surfaceSeconds"] = surface_seconds;
    }
  }
  std::cout << summary.dump() << "\n";
  return 0;
}

}  // namespace

int run_run_command(const RunOptions& o) {
  const auto error = [](const std::string& m, int code = 2) { return fail_with(m, code); };
  if (scene_format(o.scene) == "kinema-fluid") return run_fluid(o);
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
    if (auto ok = make_folder(o.out); !ok) return error(ok.error().message);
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
    progress(bar, f + 1, frames, system->store().size());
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
