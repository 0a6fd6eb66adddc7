// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "mocap_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "kinema/anim/gltf.h"
#include "kinema/core/file.h"
#include "kinema/mocap/bvh.h"
#include "kinema/mocap/stick_figure.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/pose.h"
#include "parse.h"

namespace kinema::cli {
namespace {

using json = nlohmann::ordered_json;

int bvh_error(const char* command, const std::string& message) {
  std::cerr << "kinema " << command << ": " << message << "\n";
  return 2;
}

Result<mocap::BvhImportOptions> import_options(const std::string& root_offset) {
  mocap::BvhImportOptions o;
  if (root_offset == "added") {
    o.root_offset = mocap::RootOffset::AddedToChannels;
  } else if (root_offset == "ignored") {
    o.root_offset = mocap::RootOffset::Ignored;
  } else {
    return fail("--root-offset: expected added (three.js: the ROOT OFFSET plus the position channels) or ignored (the channels absolute), found \"" +
                root_offset + "\"");
  }
  return o;
}

struct Loaded {
  mocap::Bvh bvh;
  mocap::BvhImportOptions options;
};

Result<Loaded> load(const std::string& path, const std::string& root_offset, double scale) {
  auto options = import_options(root_offset);
  if (!options) return tl::unexpected(options.error());
  if (!(scale > 0.0) || !std::isfinite(scale)) return fail("--scale: expected a factor above 0");
  auto bvh = mocap::read_bvh(path);
  if (!bvh) return tl::unexpected(bvh.error());
  if (scale != 1.0) mocap::scale_lengths(*bvh, scale);
  return Loaded{std::move(*bvh), *options};
}

json vec(std::initializer_list<float> v) {
  json a = json::array();
  for (const float x : v) a.push_back(for_output(x));
  return a;
}

}  // namespace

int run_bvh_sample(const BvhSampleOptions& o) {
  if (o.at.empty() && !(o.fps > 0.0) && o.frames.empty()) return bvh_error("sample", "give the times with --at t1,t2,..., --fps N or --frames f1,f2,...");
  auto loaded = load(o.file, o.root_offset, 1.0);
  if (!loaded) return bvh_error("sample", loaded.error().message);
  auto capture = mocap::to_motion_capture(loaded->bvh, loaded->options);
  if (!capture) return bvh_error("sample", o.file + ": " + capture.error().message);
  Result<std::vector<double>> times;
  if (!o.frames.empty()) {
    if (!o.at.empty() || o.fps > 0.0) return bvh_error("sample", "--frames: give frames, --at or --fps, not several");
    auto frames = parse_number_list(o.frames);
    if (!frames) return bvh_error("sample", frames.error().within("--frames").message);
    times = std::vector<double>();
    for (std::size_t i = 0; i < frames->size(); ++i) {
      const double f = (*frames)[i];
      if (f != std::floor(f) || f < 0.0 || f >= static_cast<double>(capture->frame_count)) {
        return bvh_error("sample", "--frames: item " + std::to_string(i) + ": expected a frame from 0 to " + std::to_string(capture->frame_count - 1));
      }
      times->push_back(f * capture->frame_time);
    }
  } else {
    times = sample_times(o.at, o.fps, capture->clip.duration(), 10'000'000);
  }
  if (!times) return bvh_error("sample", times.error().message);
  const skeleton::Skeleton& s = capture->skeleton;
  const std::size_t n = s.joint_count();
  std::vector<json> positions(n, json::array()), rotations(n, json::array());
  skeleton::ClipSampler sampler(s, capture->clip);
  skeleton::Pose pose;
  std::vector<glm::mat4> model(n);
  for (const double t : *times) {
    sampler.sample(t, pose);
    skeleton::local_to_model(s, pose, model);
    for (std::size_t j = 0; j < n; ++j) {
      const glm::vec3 p(model[j][3]);
      const glm::quat q = skeleton::decompose(model[j]).rotation;
      positions[j].push_back(vec({p.x, p.y, p.z}));
      rotations[j].push_back(vec({q.x, q.y, q.z, q.w}));
    }
  }
  json out;
  out["file"] = o.file;
  out["frames"] = capture->frame_count;
  out["frame_time"] = capture->frame_time;
  out["times"] = json::array();
  for (const double t : *times) out["times"].push_back(for_output(t));
  out["joints"] = json::array();
  for (std::size_t j = 0; j < n; ++j) {
    const int parent = s.parents()[j];
    out["joints"].push_back({{"name", s.names()[j]},
                             {"parent", parent < 0 ? json(nullptr) : json(s.names()[static_cast<std::size_t>(parent)])},
                             {"positions", std::move(positions[j])},
                             {"rotations", std::move(rotations[j])}});
  }
  std::cout << out.dump() << "\n";
  return 0;
}

int run_bvh_convert(const BvhConvertOptions& o) {
  const auto order = anim::euler_order_from_string(o.order);
  if (!order) return bvh_error("convert", "--order: expected XYZ, XZY, YXZ, YZX, ZXY or ZYX (the rotation channels' order), found \"" + o.order + "\"");
  if (o.fps < 0.0 || !std::isfinite(o.fps) || o.fps > 10000.0) return bvh_error("convert", "--fps: expected a rate from above 0 to 10000");
  if (is_bvh(o.input)) {
    auto loaded = load(o.input, o.root_offset, o.scale);
    if (!loaded) return bvh_error("convert", loaded.error().message);
    if (is_gltf(o.output)) {
      auto s = mocap::bvh_skeleton(loaded->bvh, loaded->options);
      if (!s) return bvh_error("convert", o.input + ": " + s.error().message);
      auto raw = mocap::bvh_raw_clip(loaded->bvh, loaded->options);
      if (!raw) return bvh_error("convert", o.input + ": " + raw.error().message);
      raw->name = "bvh";
      const anim::GltfAnimations file = mocap::stick_figure_gltf(*s, *raw);
      auto warnings = anim::write_gltf(o.output, file, {o.bake_fps, false});
      if (!warnings) return bvh_error("convert", warnings.error().message);
      for (const auto& w : *warnings) std::cerr << "kinema convert: warning: " << w << "\n";
      return 0;
    }
    if (is_bvh(o.output)) {
      auto capture = mocap::to_motion_capture(loaded->bvh, loaded->options);
      if (!capture) return bvh_error("convert", o.input + ": " + capture.error().message);
      mocap::BvhWriteOptions w;
      w.order = *order;
      w.frame_time = o.fps > 0.0 ? 1.0 / o.fps : capture->frame_time;
      auto text = mocap::write_bvh(capture->skeleton, capture->clip, w);
      if (!text) return bvh_error("convert", text.error().message);
      for (const auto& warning : text->warnings) std::cerr << "kinema convert: warning: " << warning << "\n";
      auto ok = write_file_atomically(o.output, text->text);
      if (!ok) return bvh_error("convert", ok.error().message);
      return 0;
    }
    return bvh_error("convert", "a .bvh converts to .gltf, .glb or .bvh, not " + o.output);
  }
  // glTF to BVH: the character's skeleton and one of its animations.
  auto character = skeleton::read_gltf_character(o.input);
  if (!character) return bvh_error("convert", character.error().message);
  if (character->clips.empty()) return bvh_error("convert", o.input + ": the file has no animations");
  const anim::Clip* chosen = &character->clips[0];
  if (!o.clip.empty()) {
    chosen = nullptr;
    std::string names;
    for (const anim::Clip& c : character->clips) {
      names += (names.empty() ? "" : ", ") + c.name();
      if (c.name() == o.clip) chosen = &c;
    }
    if (chosen == nullptr) return bvh_error("convert", "--clip: " + o.input + " has no animation \"" + o.clip + "\" (it has: " + names + ")");
  }
  mocap::BvhWriteOptions w;
  w.order = *order;
  w.frame_time = 1.0 / (o.fps > 0.0 ? o.fps : 30.0);
  auto text = mocap::write_bvh(character->skeleton, *chosen, w);
  if (!text) return bvh_error("convert", text.error().message);
  for (const auto& warning : text->warnings) std::cerr << "kinema convert: warning: " << warning << "\n";
  auto ok = write_file_atomically(o.output, text->text);
  if (!ok) return bvh_error("convert", ok.error().message);
  return 0;
}

}  // namespace kinema::cli
