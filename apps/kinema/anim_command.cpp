// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "anim_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "kinema/anim/clip_json.h"
#include "kinema/anim/gltf.h"
#include "mocap_command.h"
#include "parse.h"

namespace kinema::cli {
namespace {

using json = nlohmann::ordered_json;

constexpr const char* kSampleHelp = R"(Samples key-frame animation and prints JSON.

For a glTF file (.gltf or .glb), every animation in the file is sampled at the same times (each
from its own start; values clamp outside the keys, as glTF says), and the output is
  {"times": [...], "nodes": [{"node": index, "name": ..., "samples": [{"t": ..., "translation": [x,y,z],
   "rotation": [x,y,z,w], "scale": [x,y,z], "weights": [...]}]}]}
with the local transform of every animated node ("weights" where a weights channel animates it).
With --clip NAME only that animation is sampled.

For a Kinema clip file (.json, docs/animation.md), the output is
  {"clip": name, "times": [...], "targets": [{"node": ..., "property": ..., "type": ..., "values": [[...], ...]}]}
with one value per time for each track.

For a BVH capture (.bvh), the output is
  {"file", "frames", "frame_time", "times": [...], "joints": [{"name", "parent", "positions": [[x,y,z] per time],
   "rotations": [[x,y,z,w] per time]}]}
with every joint's world position and rotation (End Sites as "<parent>_End" joints), the file's units.
--root-offset added (three.js's BVHLoader, the default) adds the ROOT OFFSET to the root's position
channels; --root-offset ignored takes them as absolute (PyMO and others). --frames f1,f2,... samples
at frames (f x Frame Time) instead of times.

Times come from --at t1,t2,... or from --fps N: 0, 1/N, 2/N, ... up to the last key, and the last key's
time itself. Bad input prints an error naming the file and the field and exits with status 2.)";

int error(const std::string& command, const std::string& message) {
  std::cerr << "kinema " << command << ": " << message << "\n";
  return 2;
}

json vec(std::initializer_list<double> v) {
  json a = json::array();
  for (double x : v) a.push_back(for_output(x));
  return a;
}

int sample_gltf(const SampleOptions& o) {
  auto file = anim::read_gltf(o.file);
  if (!file) return error("sample", file.error().message);
  if (!o.clip.empty()) {
    auto it = std::find_if(file->clips.begin(), file->clips.end(), [&](const anim::RawClip& c) { return c.name == o.clip; });
    if (it == file->clips.end()) {
      std::string names;
      for (const auto& c : file->clips) names += (names.empty() ? "" : ", ") + c.name;
      return error("sample", "--clip: " + o.file + " has no animation named \"" + o.clip + "\" (it has: " + names + ")");
    }
    file->clips = {*it};
  }
  double end = 0.0;
  for (const auto& raw : file->clips) {
    auto clip = anim::Clip::build(raw);
    if (clip) end = std::max(end, clip->duration());
  }
  auto times = sample_times(o.at, o.fps, end, 10'000'000);
  if (!times) return error("sample", times.error().message);
  auto sampled = anim::sample_nodes(*file, *times);
  if (!sampled) return error("sample", o.file + ": " + sampled.error().message);
  json out;
  out["times"] = json::array();
  for (double t : *times) out["times"].push_back(for_output(t));
  out["nodes"] = json::array();
  for (const anim::NodeSamples& node : *sampled) {
    json n;
    n["node"] = node.node;
    if (!node.name.empty()) n["name"] = node.name;
    n["samples"] = json::array();
    for (std::size_t i = 0; i < times->size(); ++i) {
      const anim::NodePose& p = node.poses[i];
      json s;
      s["t"] = for_output((*times)[i]);
      s["translation"] = vec({p.translation.x, p.translation.y, p.translation.z});
      s["rotation"] = vec({p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w});
      s["scale"] = vec({p.scale.x, p.scale.y, p.scale.z});
      if (node.has_weights) {
        s["weights"] = json::array();
        for (double w : p.weights) s["weights"].push_back(for_output(w));
      }
      n["samples"].push_back(s);
    }
    out["nodes"].push_back(n);
  }
  std::cout << out.dump() << "\n";
  return 0;
}

int sample_clip(const SampleOptions& o) {
  auto raw = anim::read_clip_file(o.file);
  if (!raw) return error("sample", raw.error().message);
  if (!o.clip.empty() && o.clip != raw->name) {
    return error("sample", "--clip: " + o.file + " holds the clip \"" + raw->name + "\", not \"" + o.clip + "\"");
  }
  auto clip = anim::Clip::build(*raw);
  if (!clip) return error("sample", o.file + ": " + clip.error().message);
  auto times = sample_times(o.at, o.fps, clip->duration(), 10'000'000);
  if (!times) return error("sample", times.error().message);
  json out;
  out["clip"] = clip->name();
  out["times"] = json::array();
  for (double t : *times) out["times"].push_back(for_output(t));
  std::vector<float> values(clip->value_count());
  std::vector<json> per_track(clip->track_count(), json::array());
  anim::ClipCursor cursor = clip->make_cursor();
  for (double t : *times) {
    clip->sample(t, cursor, values);
    for (std::size_t i = 0; i < clip->track_count(); ++i) {
      json v = json::array();
      for (int c = 0; c < clip->track(i).components(); ++c) v.push_back(for_output(values[clip->offset(i) + static_cast<std::size_t>(c)]));
      per_track[i].push_back(clip->track(i).components() == 1 ? v[0] : v);
    }
  }
  out["targets"] = json::array();
  for (std::size_t i = 0; i < clip->track_count(); ++i) {
    out["targets"].push_back({{"node", clip->target(i).node},
                              {"property", clip->target(i).property},
                              {"type", anim::to_string(clip->track(i).type())},
                              {"values", per_track[i]}});
  }
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace

CLI::App* add_sample_command(CLI::App& app, SampleOptions& o) {
  CLI::App* cmd = app.add_subcommand("sample", "Sample a glTF file's animations, a Kinema clip or a BVH capture at times; print JSON");
  cmd->footer(kSampleHelp);
  cmd->add_option("file", o.file, "a .gltf, .glb, .bvh or Kinema clip .json file")->required();
  cmd->add_option("--at", o.at, "times in seconds: t1,t2,...");
  cmd->add_option("--fps", o.fps, "sample at this rate from 0 to the end");
  cmd->add_option("--clip", o.clip, "only the animation with this name");
  cmd->add_option("--root-offset", o.root_offset, "BVH: added (default, three.js) or ignored");
  cmd->add_option("--frames", o.frames, "BVH: frame numbers f1,f2,... (at f x Frame Time)");
  return cmd;
}

CLI::App* add_convert_command(CLI::App& app, ConvertOptions& o) {
  CLI::App* cmd = app.add_subcommand("convert", "Convert between Kinema clip files (.json), glTF (.gltf, .glb) and BVH (.bvh)");
  cmd->footer(
      "clip.json -> out.gltf|out.glb writes the clip as a glTF animation (translation, rotation, scale and\n"
      "weights tracks; STEP, LINEAR or CUBICSPLINE where exact, otherwise baked at --bake-fps).\n"
      "in.gltf|in.glb -> clip.json writes one animation (--clip NAME when the file has several).\n"
      "in.gltf|in.glb -> out.gltf|out.glb rewrites the file's nodes, skins (joints, inverse bind matrices),\n"
      "skinned meshes (positions, normals, indices, joints, weights) and animations: skins round-trip;\n"
      "materials, textures and meshes without a skin are not kept.\n"
      "walk.bvh -> walk.gltf|walk.glb writes the capture's joints as nodes, its motion as an animation and a\n"
      "skinned stick figure (a tapered bone from each joint to each child) so that any viewer shows it;\n"
      "--scale S multiplies its lengths (0.056444 takes CMU's units to metres).\n"
      "walk.bvh -> out.bvh rewrites the capture with --order (rotation channels, default ZYX) at --fps.\n"
      "A .bvh input can be cleaned on the way: --filter HZ (zero-phase low-pass), --in-place (the hips'\n"
      "travel taken out), --loop SECONDS (cut to the best loop at least that long, in place, seam blended).\n"
      "in.gltf|in.glb -> out.bvh writes the character's skeleton and one animation (--clip NAME) at --fps\n"
      "(default 30) with --order; BVH has no scale (dropped, with a warning).\n"
      "Files are written atomically: a failed conversion leaves any earlier output untouched.");
  cmd->add_option("input", o.input, "input file")->required();
  cmd->add_option("output", o.output, "output file")->required();
  cmd->add_option("--clip", o.clip, "the glTF animation to convert");
  cmd->add_option("--bake-fps", o.bake_fps, "rate for baking segments glTF cannot express (default 60)");
  cmd->add_option("--root-offset", o.root_offset, "BVH input: added (default, three.js) or ignored");
  cmd->add_option("--order", o.order, "BVH output: rotation channel order (default ZYX)");
  cmd->add_option("--fps", o.fps, "BVH output: frames a second (default: the input's, or 30)");
  cmd->add_option("--scale", o.scale, "BVH input: multiply lengths by this (default 1)");
  cmd->add_option("--filter", o.filter, "BVH input: low-pass every joint at this cutoff (Hz), without lag");
  cmd->add_flag("--in-place", o.in_place, "BVH input: take the hips' travel out (a walk in place)");
  cmd->add_option("--loop", o.loop, "BVH input: cut to the best loop at least this many seconds long, in place, seam blended");
  cmd->add_option("--loop-max", o.loop_max, "BVH input: and at most this many seconds long");
  return cmd;
}

int run_sample_command(const SampleOptions& o) {
  if (is_bvh(o.file)) return run_bvh_sample(o);
  if (!o.frames.empty()) return error("sample", "--frames: only for BVH captures (give --at or --fps)");
  if (o.at.empty() && !(o.fps > 0.0)) return error("sample", "give the times with --at t1,t2,... or --fps N");
  return is_gltf(o.file) ? sample_gltf(o) : sample_clip(o);
}

int run_convert_command(const ConvertOptions& o) {
  if (!(o.bake_fps > 0.0) || !std::isfinite(o.bake_fps) || o.bake_fps > 10000.0) {
    return error("convert", "--bake-fps: expected a rate from above 0 to 10000");
  }
  if (is_bvh(o.input) || is_bvh(o.output)) {
    return run_bvh_convert(o);
  }
  if (!is_gltf(o.input) && is_gltf(o.output)) {
    auto raw = anim::read_clip_file(o.input);
    if (!raw) return error("convert", raw.error().message);
    auto warnings = anim::write_gltf(o.output, std::span<const anim::RawClip>(&*raw, 1), {o.bake_fps, false});
    if (!warnings) return error("convert", warnings.error().message);
    for (const auto& w : *warnings) std::cerr << "kinema convert: warning: " << w << "\n";
    return 0;
  }
  if (is_gltf(o.input) && has_suffix(o.output, ".json")) {
    auto file = anim::read_gltf(o.input);
    if (!file) return error("convert", file.error().message);
    if (file->clips.empty()) return error("convert", o.input + ": the file has no animations");
    std::string names;
    for (const auto& c : file->clips) names += (names.empty() ? "" : ", ") + c.name;
    const anim::RawClip* chosen = nullptr;
    if (o.clip.empty()) {
      if (file->clips.size() > 1) {
        return error("convert", o.input + " has " + std::to_string(file->clips.size()) +
                                    " animations; choose one with --clip NAME (" + names + ")");
      }
      chosen = &file->clips[0];
    } else {
      for (const auto& c : file->clips) {
        if (c.name == o.clip) chosen = &c;
      }
      if (!chosen) return error("convert", "--clip: " + o.input + " has no animation \"" + o.clip + "\" (it has: " + names + ")");
    }
    auto ok = anim::write_clip_file(o.output, *chosen);
    if (!ok) return error("convert", ok.error().message);
    return 0;
  }
  if (is_gltf(o.input) && is_gltf(o.output)) {
    // glTF to glTF (.gltf to .glb, say): nodes, skins, skinned meshes and animations, kept.
    auto file = anim::read_gltf(o.input);
    if (!file) return error("convert", file.error().message);
    auto warnings = anim::write_gltf(o.output, *file, {o.bake_fps, false});
    if (!warnings) return error("convert", warnings.error().message);
    for (const auto& w : *warnings) std::cerr << "kinema convert: warning: " << w << "\n";
    return 0;
  }
  return error("convert", "converts a clip .json to .gltf/.glb, a .gltf/.glb to a clip .json, .gltf/.glb or .bvh, a .bvh to .gltf/.glb or .bvh, not " + o.input + " to " +
                              o.output);
}

}  // namespace kinema::cli
