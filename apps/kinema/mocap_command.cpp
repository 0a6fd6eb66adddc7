// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "mocap_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "kinema/anim/gltf.h"
#include "kinema/core/file.h"
#include "kinema/mocap/bone_map.h"
#include "kinema/mocap/bvh.h"
#include "kinema/mocap/cleanup.h"
#include "kinema/mocap/retarget.h"
#include "kinema/mocap/retarget_motion.h"
#include "kinema/mocap/stick_figure.h"
#include "kinema/mocap/walk.h"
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

int run_bvh_sample(const SampleOptions& o) {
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

int run_bvh_convert(const ConvertOptions& o) {
  const auto order = anim::euler_order_from_string(o.order);
  if (!order) return bvh_error("convert", "--order: expected XYZ, XZY, YXZ, YZX, ZXY or ZYX (the rotation channels' order), found \"" + o.order + "\"");
  if (o.fps < 0.0 || !std::isfinite(o.fps) || o.fps > 10000.0) return bvh_error("convert", "--fps: expected a rate from above 0 to 10000");
  if (is_bvh(o.input)) {
    auto loaded = load(o.input, o.root_offset, o.scale);
    if (!loaded) return bvh_error("convert", loaded.error().message);
    if (!is_gltf(o.output) && !is_bvh(o.output)) return bvh_error("convert", "a .bvh converts to .gltf, .glb or .bvh, not " + o.output);
    if (o.filter < 0.0 || !std::isfinite(o.filter)) return bvh_error("convert", "--filter: expected a cutoff in Hz above 0");
    if (o.loop < 0.0 || !std::isfinite(o.loop)) return bvh_error("convert", "--loop: expected a length in seconds above 0");
    auto s = mocap::bvh_skeleton(loaded->bvh, loaded->options);
    if (!s) return bvh_error("convert", o.input + ": " + s.error().message);
    auto raw = mocap::bvh_raw_clip(loaded->bvh, loaded->options);
    if (!raw) return bvh_error("convert", o.input + ": " + raw.error().message);
    const double frame_time = o.fps > 0.0 ? 1.0 / o.fps : loaded->bvh.frame_time;
    if (o.filter > 0.0 || o.in_place || o.loop > 0.0) {
      // Clean-up on evenly spaced poses, then back into a clip.
      auto clip = anim::Clip::build(*raw);
      if (!clip) return bvh_error("convert", o.input + ": " + clip.error().message);
      auto poses = mocap::sample_poses(*s, *clip, frame_time);
      if (!poses) return bvh_error("convert", poses.error().message);
      const mocap::BoneMap map = mocap::guess_bone_map(*s);
      if ((o.in_place || o.loop > 0.0) && map[mocap::HumanBone::Hips] < 0) {
        return bvh_error("convert", o.input + ": no hips found among the joints (--in-place and --loop need them)");
      }
      if (o.filter > 0.0) {
        if (auto ok = mocap::filter_poses(*s, *poses, o.filter); !ok) return bvh_error("convert", "--filter: " + ok.error().message);
      }
      if (o.loop > 0.0) {
        mocap::LoopOptions lo;
        lo.min_seconds = o.loop;
        lo.max_seconds = o.loop_max;
        auto loop = mocap::find_loop(*s, map, *poses, lo);
        if (!loop) return bvh_error("convert", "--loop: " + loop.error().message);
        auto looped = mocap::make_loop(*s, map, *poses, *loop);
        if (!looped) return bvh_error("convert", "--loop: " + looped.error().message);
        std::cerr << "kinema convert: loop of frames " << loop->first << " to " << loop->last << " at " << 1.0 / frame_time
                  << " frames a second, pose distance " << loop->distance << "\n";
        *poses = std::move(looped->poses);
      } else if (o.in_place) {
        if (auto motion = mocap::extract_root_motion(*s, map, *poses); !motion) return bvh_error("convert", motion.error().message);
      }
      raw = mocap::to_raw_clip(*s, *poses);
    }
    raw->name = "bvh";
    if (is_gltf(o.output)) {
      const anim::GltfAnimations file = mocap::stick_figure_gltf(*s, *raw);
      auto warnings = anim::write_gltf(o.output, file, {o.bake_fps, false});
      if (!warnings) return bvh_error("convert", warnings.error().message);
      for (const auto& w : *warnings) std::cerr << "kinema convert: warning: " << w << "\n";
      return 0;
    }
    auto clip = anim::Clip::build(*raw);
    if (!clip) return bvh_error("convert", clip.error().message);
    mocap::BvhWriteOptions w;
    w.order = *order;
    w.frame_time = frame_time;
    auto text = mocap::write_bvh(*s, *clip, w);
    if (!text) return bvh_error("convert", text.error().message);
    for (const auto& warning : text->warnings) std::cerr << "kinema convert: warning: " << warning << "\n";
    auto ok = write_file_atomically(o.output, text->text);
    if (!ok) return bvh_error("convert", ok.error().message);
    return 0;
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

namespace {

constexpr const char* kRetargetHelp = R"(Retargets a BVH capture onto a glTF character and writes the character (nodes, skins, skinned
meshes) with the retargeted motion as its animation, sampled at --fps (default 30).

Bones are matched through VRM's humanoid bone names (hips, spine, chest, upperChest, neck, head,
left/right Shoulder, UpperArm, LowerArm, Hand, UpperLeg, LowerLeg, Foot, Toes). The character's map
is --map FILE (a kinema-bone-map JSON file, docs/mocap.md) or guessed from its joints' names and
hierarchy; --save-map FILE writes the map used, to check and edit. The capture's map is --source-map
cmu|mixamo|vrm|FILE or guessed. Each mapped bone turns as the capture's does from its rest pose, after
a correction from the capture's rest direction to the character's (a T-pose capture drives an A-pose
character); the hips travel the capture's path scaled by the ratio of the hip heights (--in-place
keeps them over their rest spot); hands and feet are then placed by two-bone IK where the capture's
are about the shoulders and hips in limb lengths (--no-limb-ik leaves them to the rotations).
--scale multiplies the capture's lengths first. Clean-up on the retargeted motion: --filter HZ
low-passes every joint without lag (rotations on their logarithms), --fix-feet finds the feet's
contacts with the ground and holds each planted foot still by two-bone IK (the skate before and after
is printed on stderr). Bad input (a malformed capture, a map naming a joint
the skeleton lacks, a character without a skin) prints an error naming the file and entry, exits with
status 2 and writes nothing.)";

Result<mocap::BoneMap> map_for(const std::string& given, const skeleton::Skeleton& s, bool allow_preset) {
  if (given.empty()) return mocap::guess_bone_map(s);
  if (allow_preset) {
    if (const auto preset = mocap::bone_map_preset_from_string(given)) return mocap::preset_bone_map(s, *preset);
  }
  return mocap::read_bone_map_file(given, s);
}

}  // namespace

CLI::App* add_retarget_command(CLI::App& app, RetargetOptions& o) {
  CLI::App* cmd = app.add_subcommand("retarget", "Retarget a BVH capture onto a glTF character and write the animated character");
  cmd->footer(kRetargetHelp);
  cmd->add_option("capture", o.capture, "a .bvh capture")->required();
  cmd->add_option("character", o.character, "a .gltf or .glb character with a skin")->required();
  cmd->add_option("output", o.output, "the .gltf or .glb to write")->required();
  cmd->add_option("--map", o.map, "the character's bone map (kinema-bone-map JSON); default: guessed");
  cmd->add_option("--source-map", o.source_map, "the capture's: cmu, mixamo, vrm or a file; default: guessed");
  cmd->add_option("--save-map", o.save_map, "write the character's bone map here");
  cmd->add_option("--fps", o.fps, "frames a second of the written animation (default 30)");
  cmd->add_option("--scale", o.scale, "multiply the capture's lengths by this first (default 1)");
  cmd->add_option("--root-offset", o.root_offset, "the capture's ROOT OFFSET: added (default, three.js) or ignored");
  cmd->add_flag("--in-place", o.in_place, "keep the hips over their rest spot");
  cmd->add_flag("--no-limb-ik", o.no_limb_ik, "leave hands and feet to the rotations");
  cmd->add_option("--filter", o.filter, "low-pass the retargeted motion at this cutoff (Hz)");
  cmd->add_flag("--fix-feet", o.fix_feet, "hold planted feet still (foot-skate removal)");
  return cmd;
}

int run_retarget_command(const RetargetOptions& o) {
  constexpr const char* kCommand = "retarget";
  if (!is_bvh(o.capture)) return bvh_error(kCommand, o.capture + ": expected a .bvh capture");
  if (!is_gltf(o.character)) return bvh_error(kCommand, o.character + ": expected a .gltf or .glb character");
  if (!is_gltf(o.output)) return bvh_error(kCommand, o.output + ": expected a .gltf or .glb file name to write");
  if (!(o.fps > 0.0) || !std::isfinite(o.fps) || o.fps > 1000.0) return bvh_error(kCommand, "--fps: expected a rate from above 0 to 1000");
  auto loaded = load(o.capture, o.root_offset, o.scale);
  if (!loaded) return bvh_error(kCommand, loaded.error().message);
  auto capture = mocap::to_motion_capture(loaded->bvh, loaded->options);
  if (!capture) return bvh_error(kCommand, o.capture + ": " + capture.error().message);
  auto file = anim::read_gltf(o.character);
  if (!file) return bvh_error(kCommand, file.error().message);
  auto character = skeleton::character_from_gltf(*file, o.character);
  if (!character) return bvh_error(kCommand, character.error().message);
  if (character->skins.empty()) return bvh_error(kCommand, o.character + ": the file has no skin to retarget onto");
  auto source_map = map_for(o.source_map, capture->skeleton, true);
  if (!source_map) return bvh_error(kCommand, source_map.error().message);
  auto target_map = map_for(o.map, character->skeleton, false);
  if (!target_map) return bvh_error(kCommand, target_map.error().message);
  mocap::RetargetOptions options;
  options.root_motion = !o.in_place;
  options.limb_ik = !o.no_limb_ik;
  auto retargeter = mocap::Retargeter::build(capture->skeleton, *source_map, character->skeleton, *target_map, options);
  if (!retargeter) return bvh_error(kCommand, retargeter.error().message + (o.map.empty() ? " (the character's map was guessed: give one with --map)" : ""));
  if (o.filter < 0.0 || !std::isfinite(o.filter)) return bvh_error(kCommand, "--filter: expected a cutoff in Hz above 0");
  mocap::MotionCleanup cleanup;
  cleanup.filter = o.filter;
  cleanup.fix_feet = o.fix_feet;
  auto motion = mocap::retarget_motion(*retargeter, capture->clip, *target_map, 1.0 / o.fps, cleanup);
  if (!motion) return bvh_error(kCommand, motion.error().message);
  if (o.fix_feet) {
    std::cerr << "kinema retarget: foot skate " << motion->skate_before << " before, " << motion->skate_after << " after (the character's units)\n";
  }
  auto clip = mocap::to_raw_clip(character->skeleton, motion->poses);
  clip.name = "retargeted";
  if (!o.save_map.empty()) {
    auto ok = write_file_atomically(o.save_map, mocap::bone_map_to_json_text(*target_map, character->skeleton));
    if (!ok) return bvh_error(kCommand, ok.error().message);
  }
  file->clips.assign(1, std::move(clip));
  auto warnings = anim::write_gltf(o.output, *file, {60.0, false});
  if (!warnings) return bvh_error(kCommand, warnings.error().message);
  for (const auto& w : *warnings) std::cerr << "kinema retarget: warning: " << w << "\n";
  std::cerr << "kinema retarget: " << retargeter->bones().size() << " bones mapped, hips scaled by " << retargeter->scale() << "\n";
  return 0;
}

CLI::App* add_walk_command(CLI::App& app, WalkOptions& o) {
  CLI::App* cmd = app.add_subcommand("walk", "Write a procedural walk as a BVH capture (the studio's example)");
  cmd->footer(R"(A figure named as the CMU database's captures are (Hips, LeftUpLeg, ..., metres, facing +z) walks
straight along +z: each foot planted for --duty of the gait cycle, its ankle still, then swung one
stride forward on a cycloid; the hips bob, sway and turn; legs by two-bone IK, arms swinging against
the legs. scenes/mocap/walk.bvh is `kinema walk scenes/mocap/walk.bvh` (docs/mocap.md).)");
  cmd->add_option("output", o.output, "the .bvh to write")->required();
  cmd->add_option("--speed", o.speed, "metres a second (default 1)");
  cmd->add_option("--cycle", o.cycle, "seconds per gait cycle, two steps (default 1)");
  cmd->add_option("--duty", o.duty, "the share of a cycle each foot is down, above 0.5 and below 1 (default 0.6)");
  cmd->add_option("--seconds", o.seconds, "the capture's length (default 4)");
  cmd->add_option("--fps", o.fps, "frames a second (default 60)");
  cmd->add_option("--step-height", o.step_height, "the swinging ankle's lift in metres (default 0.08)");
  return cmd;
}

int run_walk_command(const WalkOptions& o) {
  constexpr const char* kCommand = "walk";
  if (!is_bvh(o.output)) return bvh_error(kCommand, o.output + ": expected a .bvh file name to write");
  mocap::WalkSettings settings;
  settings.speed = o.speed;
  settings.cycle = o.cycle;
  settings.duty = o.duty;
  settings.seconds = o.seconds;
  settings.fps = o.fps;
  settings.step_height = o.step_height;
  auto walk = mocap::procedural_walk(settings);
  if (!walk) return bvh_error(kCommand, walk.error().message);
  mocap::BvhWriteOptions options;
  options.frame_time = walk->frame_time;
  auto text = mocap::write_bvh(walk->skeleton, walk->clip, options);
  if (!text) return bvh_error(kCommand, text.error().message);
  if (auto ok = write_file_atomically(o.output, text->text); !ok) return bvh_error(kCommand, ok.error().message);
  return 0;
}

}  // namespace kinema::cli
