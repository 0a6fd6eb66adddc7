// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "skeleton_command.h"

#include <cmath>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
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

int error(const std::string& message) {
  std::cerr << "kinema pose: " << message << "\n";
  return 2;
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
