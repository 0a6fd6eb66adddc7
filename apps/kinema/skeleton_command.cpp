// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "skeleton_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/ik_chain_file.h"
#include "kinema/skeleton/ik_solvers.h"
#include "kinema/skeleton/pose.h"
#include "parse.h"

namespace kinema::cli {
namespace {

using json = nlohmann::ordered_json;

constexpr const char* kPoseHelp = R"(Poses a glTF character and prints JSON in the shape of ../shared/data's reference_skinning.json:
  {"description", "model", "animation", "times": [...],
   "meshes": [{"name", "vertexCount", "vertices": [indices], "positions": [[x0,y0,z0, x1,y1,z1, ...] per time]}],
   "joints": [{"name", "positions": [[x,y,z] per time]}]}
Joints are the first skin's, in the skin's order, at their world positions; vertices are every
--every K-th vertex of each skinned mesh primitive, skinned in world space (glTF: the skinned mesh
node's own transform is not used).

The clip is the first animation, or --clip NAME. Times come from --at t1,t2,... or --fps N (0, 1/N,
... up to the clip's duration, and the duration itself). With --loop repeat (the default, as
three.js's AnimationAction plays) a time at or past the duration wraps to the start; --loop clamp
holds the last key. --method linear (three.js, glTF) or dual-quaternion (Kavan et al. 2007).
Bad input prints an error naming the file and the accessor or field and exits with status 2.)";

int error(const std::string& message, const char* command = "pose") {
  std::cerr << "kinema " << command << ": " << message << "\n";
  return 2;
}

constexpr const char* kIkHelp = R"(Solves a chain (a kinema-ik-chain JSON file, docs/schema/ik-chain.schema.json) from its rest pose
towards --target x,y,z (model space, metres), and optionally --orientation x,y,z,w (the effector
joint's model rotation, a quaternion), and prints
  {"solver", "reached", "iterations", "error", "angular_error",
   "joints": [{"name", "position": [x,y,z] (model space), "rotation": [x,y,z,w] (local)}]}
reached is true exactly when error <= --tolerance (and angular_error <= 1e-3 rad with an
orientation). A tree (joints with "parent") has an end effector per branch: give one --target per
end effector, in the file's depth-first order, and fabrik (with sub-bases where branches meet) or a
Jacobian solver, which solve all together; error is then the largest. Solvers: ccd (Wang and Chen 1991), fabrik (Aristidou and Lasenby 2011, the default),
jacobian-transpose (Wolovich and Elliott 1984), dls (Wampler 1986), sdls (Buss and Kim 2005), two-bone
(three joints only). Every solver keeps to the file's joint limits. A target out of reach is not an
error: the chain stretches towards it and reached is false. Bad input (a malformed file, a limit with
min above max, a non-finite target) prints an error naming the file and JSON path or the option and
exits with status 2, printing nothing on stdout.)";

Result<std::vector<double>> finite_numbers(const std::string& text, std::size_t count, const std::string& option, const char* shape) {
  auto v = parse_number_list(text);
  if (!v) return tl::unexpected(v.error().within(option));
  if (v->size() != count) return fail(option + ": expected " + shape + ", found " + std::to_string(v->size()) + " numbers");
  // Solved in float: a number past a million (metres, or a quaternion component) is a mistake, and
  // past float's range it would turn into infinity.
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (std::abs((*v)[i]) > 1e6) {
      char shown[32];
      std::snprintf(shown, sizeof shown, "%g", (*v)[i]);
      return fail(option + ": item " + std::to_string(i) + ": " + shown + " is out of range (at most 1e6 in size)");
    }
  }
  return v;
}

}  // namespace

CLI::App* add_pose_command(CLI::App& app, PoseOptions& o) {
  CLI::App* cmd = app.add_subcommand("pose", "Pose a glTF character at times: world joint and skinned vertex positions as JSON");
  cmd->footer(kPoseHelp);
  cmd->add_option("file", o.file, "a .gltf or .glb file with a skin")->required();
  cmd->add_option("--clip", o.clip, "the animation to play (default: the first)");
  cmd->add_option("--at", o.at, "times in seconds: t1,t2,...");
  cmd->add_option("--fps", o.fps, "sample at this rate from 0 to the clip's duration");
  cmd->add_option("--every", o.every, "print every K-th vertex (default 1)");
  cmd->add_option("--method", o.method, "linear or dual-quaternion (default linear)");
  cmd->add_option("--loop", o.loop, "repeat (default) or clamp");
  return cmd;
}

CLI::App* add_ik_command(CLI::App& app, IkOptions& o) {
  CLI::App* cmd = app.add_subcommand("ik", "Solve an IK chain file towards a target: reached, iterations, error and the joints as JSON");
  cmd->footer(kIkHelp);
  cmd->add_option("file", o.file, "a kinema-ik-chain .json file")->required();
  cmd->add_option("--target", o.targets, "x,y,z in model space (metres); once per end effector of a tree")->required()->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--orientation", o.orientation, "x,y,z,w: the effector joint's model rotation");
  cmd->add_option("--solver", o.solver, skeleton::ik_solver_names() + " (default fabrik)");
  cmd->add_option("--tolerance", o.tolerance, "metres (default 0.001)");
  cmd->add_option("--max-iterations", o.max_iterations, "sweeps or steps at most (default 100)");
  return cmd;
}

int run_ik_command(const IkOptions& o) {
  const auto ik_error = [](const std::string& m) { return error(m, "ik"); };
  if (skeleton::find_ik_solver(o.solver) == nullptr) {
    return ik_error("--solver: expected " + skeleton::ik_solver_names() + ", found \"" + o.solver + "\"");
  }
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) return ik_error("--tolerance: expected a positive number of metres");
  if (o.max_iterations < 1 || o.max_iterations > 1'000'000) return ik_error("--max-iterations: expected a whole number from 1 to 1000000");
  std::vector<skeleton::IkGoal> goals;
  for (const std::string& text : o.targets) {
    auto target = finite_numbers(text, 3, "--target", "x,y,z");
    if (!target) return ik_error(target.error().message);
    goals.emplace_back(glm::vec3((*target)[0], (*target)[1], (*target)[2]));
  }
  skeleton::IkGoal& goal = goals[0];
  if (!o.orientation.empty()) {
    auto q = finite_numbers(o.orientation, 4, "--orientation", "x,y,z,w");
    if (!q) return ik_error(q.error().message);
    const glm::quat rotation(static_cast<float>((*q)[3]), static_cast<float>((*q)[0]), static_cast<float>((*q)[1]), static_cast<float>((*q)[2]));
    if (!(glm::length(rotation) > 1e-6F)) return ik_error("--orientation: expected a non-zero quaternion x,y,z,w");
    goal.orientation = glm::normalize(rotation);
  }
  auto file = skeleton::read_ik_chain_file(o.file);
  if (!file) return ik_error(file.error().message);
  const std::size_t effectors = file->paths.size();
  if (goals.size() != effectors) {
    return ik_error("--target: " + o.file + " has " + std::to_string(effectors) + " end effector" + (effectors == 1 ? "" : "s") +
                    "; give as many targets, found " + std::to_string(goals.size()));
  }
  const skeleton::IkChain chain = file->chain();
  if (auto ok = skeleton::validate_chain(file->skeleton, chain); !ok) return ik_error(o.file + ": " + ok.error().message);
  skeleton::IkSettings settings;
  settings.tolerance = static_cast<float>(o.tolerance);
  settings.max_iterations = o.max_iterations;
  skeleton::Pose pose = file->skeleton.rest_pose();
  std::vector<glm::mat4> model(file->skeleton.joint_count());
  skeleton::local_to_model(file->skeleton, pose, model);
  std::vector<skeleton::IkEffector> all;
  for (std::size_t k = 0; k < effectors; ++k) all.push_back({file->chain(k), goals[k], 1.0F});
  auto solved = skeleton::solve_ik(o.solver, file->skeleton, all, settings, pose, model);
  if (!solved) return ik_error("--solver " + o.solver + ": " + solved.error().message + " (" + o.file + ")");
  const skeleton::IkResult& r = *solved;
  json out;
  out["solver"] = o.solver;
  out["reached"] = r.reached;
  out["iterations"] = r.iterations;
  out["error"] = for_output(r.error);
  out["angular_error"] = for_output(r.angular_error);
  out["joints"] = json::array();
  for (std::size_t j = 0; j < file->skeleton.joint_count(); ++j) {
    const glm::vec4& p = model[j][3];
    const glm::quat& q = pose.rotation[j];
    out["joints"].push_back({{"name", file->skeleton.names()[j]},
                             {"position", json::array({for_output(p.x), for_output(p.y), for_output(p.z)})},
                             {"rotation", json::array({for_output(q.x), for_output(q.y), for_output(q.z), for_output(q.w)})}});
  }
  std::cout << out.dump() << "\n";
  return 0;
}

int run_pose_command(const PoseOptions& o) {
  if (o.at.empty() && !(o.fps > 0.0)) return error("give the times with --at t1,t2,... or --fps N");
  if (o.every < 1) return error("--every: expected a whole number from 1, found " + std::to_string(o.every));
  skeleton::SkinningMethod method = skeleton::SkinningMethod::LinearBlend;
  if (o.method == "dual-quaternion") method = skeleton::SkinningMethod::DualQuaternionKavan2007;
  else if (o.method != "linear") return error("--method: expected linear or dual-quaternion, found \"" + o.method + "\"");
  if (o.loop != "repeat" && o.loop != "clamp") return error("--loop: expected repeat or clamp, found \"" + o.loop + "\"");
  auto character = skeleton::read_gltf_character(o.file);
  if (!character) return error(character.error().message);
  const skeleton::Character& c = *character;
  if (c.skins.empty()) return error(o.file + ": the file has no skin");
  const anim::Clip* clip = nullptr;
  std::string names;
  for (const anim::Clip& k : c.clips) {
    names += (names.empty() ? "" : ", ") + k.name();
    if (o.clip.empty() ? clip == nullptr : k.name() == o.clip) clip = &k;
  }
  if (!o.clip.empty() && clip == nullptr) return error("--clip: " + o.file + " has no animation named \"" + o.clip + "\" (it has: " + names + ")");
  const double duration = clip != nullptr ? clip->duration() : 0.0;
  auto sampled = sample_times(o.at, o.fps, duration, 100'000);
  if (!sampled) return error(sampled.error().message);
  const std::vector<double>& times = *sampled;

  json out;
  out["description"] = "Kinema pose of " + o.file + (o.method == "linear" ? " (linear blend skinning)" : " (dual quaternion skinning)");
  out["model"] = o.file.substr(o.file.find_last_of('/') + 1);
  out["animation"] = clip != nullptr ? clip->name() : "";
  out["times"] = json::array();
  for (double t : times) out["times"].push_back(for_output(t));
  std::vector<json> mesh_frames(c.meshes.size(), json::array());
  std::vector<json> joint_frames(c.skins[0].joints.size(), json::array());

  skeleton::Pose pose = c.skeleton.rest_pose();
  std::vector<glm::mat4> world(c.skeleton.joint_count());
  std::vector<std::vector<glm::mat4>> matrices(c.meshes.size());
  std::vector<std::vector<float>> positions(c.meshes.size());
  for (std::size_t m = 0; m < c.meshes.size(); ++m) {
    matrices[m].resize(c.meshes[m].skin.joint_count());
    positions[m].resize(3 * c.meshes[m].skin.vertex_count());
  }
  std::optional<skeleton::ClipSampler> sampler;
  if (clip != nullptr) sampler.emplace(c.skeleton, *clip);
  for (double t : times) {
    double at = t;
    if (o.loop == "repeat" && duration > 0.0) at = t - duration * std::floor(t / duration);
    if (sampler) sampler->sample(at, pose);
    skeleton::local_to_model(c.skeleton, pose, world);
    for (std::size_t j = 0; j < c.skins[0].joints.size(); ++j) {
      const glm::vec4& p = world[static_cast<std::size_t>(c.skins[0].joints[j])][3];
      joint_frames[j].push_back(json::array({for_output(p.x), for_output(p.y), for_output(p.z)}));
    }
    for (std::size_t m = 0; m < c.meshes.size(); ++m) {
      skeleton::skinning_matrices(c.meshes[m].skin, world, matrices[m]);
      skeleton::skin_vertices(c.meshes[m].skin, method, matrices[m], positions[m]);
      json frame = json::array();
      for (std::size_t v = 0; v < c.meshes[m].skin.vertex_count(); v += static_cast<std::size_t>(o.every)) {
        for (int k = 0; k < 3; ++k) frame.push_back(for_output(positions[m][3 * v + static_cast<std::size_t>(k)]));
      }
      mesh_frames[m].push_back(std::move(frame));
    }
  }
  out["meshes"] = json::array();
  for (std::size_t m = 0; m < c.meshes.size(); ++m) {
    json vertices = json::array();
    for (std::size_t v = 0; v < c.meshes[m].skin.vertex_count(); v += static_cast<std::size_t>(o.every)) vertices.push_back(v);
    out["meshes"].push_back({{"name", c.meshes[m].name},
                             {"vertexCount", c.meshes[m].skin.vertex_count()},
                             {"vertices", vertices},
                             {"positions", mesh_frames[m]}});
  }
  out["joints"] = json::array();
  for (std::size_t j = 0; j < c.skins[0].joints.size(); ++j) {
    out["joints"].push_back({{"name", c.skeleton.names()[static_cast<std::size_t>(c.skins[0].joints[j])]}, {"positions", joint_frames[j]}});
  }
  for (const std::string& w : c.warnings) std::cerr << "kinema pose: warning: " << w << "\n";
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace kinema::cli
