// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// kinema: the command-line tool. Each capability adds a subcommand.
#include <iostream>

#include <CLI/CLI.hpp>

#include "anim_command.h"
#include "curve_command.h"
#include "mesh_command.h"
#include "mocap_command.h"
#include "run_command.h"
#include "skeleton_command.h"

int main(int argc, char** argv) {
  CLI::App app{"kinema: key-frame animation, curves and splines, skeletons and skinning, particles, fluids and their surfaces.\n"
               "Run `kinema COMMAND --help` for the options of a command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "kinema 0.1.0");

  kinema::cli::CurveOptions curve_options;
  CLI::App* curve = kinema::cli::add_curve_command(app, curve_options);
  kinema::cli::SampleOptions sample_options;
  CLI::App* sample = kinema::cli::add_sample_command(app, sample_options);
  kinema::cli::ConvertOptions convert_options;
  CLI::App* convert = kinema::cli::add_convert_command(app, convert_options);
  kinema::cli::RunOptions run_options;
  CLI::App* run = kinema::cli::add_run_command(app, run_options);
  kinema::cli::MeshOptions mesh_options;
  CLI::App* mesh = kinema::cli::add_mesh_command(app, mesh_options);
  kinema::cli::PoseOptions pose_options;
  CLI::App* pose = kinema::cli::add_pose_command(app, pose_options);
  kinema::cli::IkOptions ik_options;
  CLI::App* ik = kinema::cli::add_ik_command(app, ik_options);
  kinema::cli::RetargetOptions retarget_options;
  CLI::App* retarget = kinema::cli::add_retarget_command(app, retarget_options);
  kinema::cli::WalkOptions walk_options;
  CLI::App* walk = kinema::cli::add_walk_command(app, walk_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // every usage error exits with status 2, as documented
  }
  if (curve->parsed()) {
    curve_options.degree_given = curve->count("--degree") > 0;
    return kinema::cli::run_curve_command(curve_options);
  }
  if (sample->parsed()) return kinema::cli::run_sample_command(sample_options);
  if (convert->parsed()) return kinema::cli::run_convert_command(convert_options);
  if (run->parsed()) return kinema::cli::run_run_command(run_options);
  if (mesh->parsed()) return kinema::cli::run_mesh_command(mesh_options);
  if (pose->parsed()) return kinema::cli::run_pose_command(pose_options);
  if (ik->parsed()) return kinema::cli::run_ik_command(ik_options);
  if (retarget->parsed()) return kinema::cli::run_retarget_command(retarget_options);
  if (walk->parsed()) return kinema::cli::run_walk_command(walk_options);
  return 2;
}
