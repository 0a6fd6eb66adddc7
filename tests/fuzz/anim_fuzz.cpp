// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// libFuzzer over the animation file readers: the first byte picks the reader (a Kinema clip in JSON,
// a glTF file in JSON form, a binary .glb, an IK chain file, a BVH capture, a bone map, a Live Link
// Face CSV, a marker CSV or JSON file), the rest is the file. A glTF file's morph targets are built into blend shapes and
// evaluated; a CSV that reads is written and must read back the same. Whatever a reader accepts is also
// built and sampled, so that a file that reads cleanly cannot crash playback either; a glTF file's
// skins are also built into a character (kinema::skeleton), posed and skinned both ways; an IK chain
// that reads is solved by every solver, and no solver may leave its limits.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "kinema/anim/clip_json.h"
#include "kinema/anim/gltf.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/ik_chain_file.h"
#include "kinema/skeleton/ik_solvers.h"
#include "kinema/skeleton/ik_sdls_buss2005.h"
#include "kinema/skeleton/pose.h"
#include "kinema/mocap/bone_map.h"
#include "kinema/mocap/bvh.h"
#include "kinema/morph/blend_shapes.h"
#include "kinema/morph/live_link.h"
#include "kinema/morph/markers.h"

namespace {

void play(const kinema::anim::RawClip& raw) {
  auto clip = kinema::anim::Clip::build(raw);
  if (!clip) return;
  std::vector<float> out(clip->value_count());
  kinema::anim::ClipCursor cursor = clip->make_cursor();
  const double d = clip->duration();
  for (double t : {-1.0, 0.0, 0.25 * d, 0.5 * d, d, 2.0 * d + 0.1, 0.1 * d}) {
    clip->sample(t, cursor, out);
    clip->sample(t, out);
  }
}

void pose_and_skin(const kinema::anim::GltfAnimations& file) {
  using namespace kinema::skeleton;
  auto character = character_from_gltf(file, "fuzz.gltf");
  if (!character) return;
  Pose pose = character->skeleton.rest_pose();
  std::vector<glm::mat4> world(character->skeleton.joint_count());
  for (const auto& clip : character->clips) {
    ClipSampler sampler(character->skeleton, clip);
    sampler.sample(0.5 * clip.duration(), pose);
  }
  local_to_model(character->skeleton, pose, world);
  for (const CharacterMesh& mesh : character->meshes) {
    std::vector<glm::mat4> matrices(mesh.skin.joint_count());
    skinning_matrices(mesh.skin, world, matrices);
    std::vector<float> positions(3 * mesh.skin.vertex_count()), normals(positions.size());
    skin_vertices(mesh.skin, SkinningMethod::LinearBlend, matrices, positions, normals);
    skin_vertices(mesh.skin, SkinningMethod::DualQuaternionKavan2007, matrices, positions, normals);
  }
}

void solve_every_way(const kinema::skeleton::IkChainFile& file) {
  using namespace kinema::skeleton;
  if (file.paths.empty()) return;
  const IkChain chain = file.chain();
  if (!validate_chain(file.skeleton, chain)) return;
  IkSettings settings;
  settings.max_iterations = 20;
  for (const IkSolverEntry& solver : ik_solvers()) {
    if (solver.joints != 0) continue;  // two-bone takes three joints exactly
    const IkChainSolver solve = solver.chain;
    Pose pose = file.skeleton.rest_pose();
    std::vector<glm::mat4> model(file.skeleton.joint_count());
    local_to_model(file.skeleton, pose, model);
    const IkResult r = solve(file.skeleton, chain, IkGoal(glm::vec3(0.3F, 0.5F, -0.2F)), settings, pose, model);
    if (r.iterations > settings.max_iterations) __builtin_trap();
    (void)r;
    for (std::size_t j = 0; j < file.skeleton.joint_count(); ++j) {
      if (limit_excess(file.limits[j], file.skeleton.rest_pose().rotation[j], pose.rotation[j]) > 1e-3F) __builtin_trap();
    }
  }
}

// Every end effector at once (a tree), by the Jacobian solvers.
void solve_tree(const kinema::skeleton::IkChainFile& file) {
  using namespace kinema::skeleton;
  std::vector<IkEffector> effectors;
  for (std::size_t k = 0; k < file.paths.size() && k < 8; ++k) effectors.push_back({file.chain(k), IkGoal(glm::vec3(0.1F * static_cast<float>(k), 0.4F, 0.2F)), 1.0F});
  if (effectors.empty()) return;
  IkSettings settings;
  settings.max_iterations = 10;
  Pose pose = file.skeleton.rest_pose();
  std::vector<glm::mat4> model(file.skeleton.joint_count());
  local_to_model(file.skeleton, pose, model);
  (void)solve_sdls_buss2005(file.skeleton, effectors, settings, pose, model);
  for (std::size_t j = 0; j < file.skeleton.joint_count(); ++j) {
    if (limit_excess(file.limits[j], file.skeleton.rest_pose().rotation[j], pose.rotation[j]) > 1e-3F) __builtin_trap();
  }
}

// A BVH capture read, played, written in another rotation order and read again.
void play_bvh(std::string_view text) {
  using namespace kinema::mocap;
  auto bvh = parse_bvh(text, "fuzz.bvh");
  if (!bvh) return;
  for (const RootOffset convention : {RootOffset::AddedToChannels, RootOffset::Ignored}) {
    BvhImportOptions options;
    options.root_offset = convention;
    auto capture = to_motion_capture(*bvh, options);
    if (!capture) continue;
    kinema::skeleton::Pose pose;
    frame_pose(*bvh, bvh->frame_count - 1, options, capture->skeleton, pose);
    BvhWriteOptions w;
    w.order = kinema::anim::EulerOrder::YXZ;
    w.frame_time = capture->clip.duration() / 8.0 + 1e-3;
    auto written = write_bvh(capture->skeleton, capture->clip, w);
    if (!written) continue;
    auto again = parse_bvh(written->text, "again.bvh");
    if (!again) __builtin_trap();  // what the writer writes, the reader reads
  }
}

// A bone map JSON text on a skeleton with RiggedFigure's joint names (a chain; names are what
// the reader checks), written back and read again.
void read_bone_map(std::string_view text) {
  static const kinema::skeleton::Skeleton skeleton = [] {
    kinema::skeleton::RawSkeleton raw;
    for (const char* name : {"torso_joint_1", "torso_joint_2", "torso_joint_3", "neck_joint_1", "neck_joint_2", "arm_joint_L_1", "arm_joint_L_2",
                             "arm_joint_L_3", "arm_joint_R_1", "arm_joint_R_2", "arm_joint_R_3", "leg_joint_L_1", "leg_joint_L_2", "leg_joint_L_3",
                             "leg_joint_L_5", "leg_joint_R_1", "leg_joint_R_2", "leg_joint_R_3", "leg_joint_R_5"}) {
      kinema::skeleton::RawJoint j;
      j.name = name;
      j.parent = static_cast<int>(raw.joints.size()) - 1;
      j.rest.translation = glm::vec3(0.0F, 0.1F, 0.0F);
      raw.joints.push_back(j);
    }
    return kinema::skeleton::Skeleton::build(raw).value();
  }();
  auto map = kinema::mocap::bone_map_from_json_text(text, skeleton);
  if (!map) return;
  auto again = kinema::mocap::bone_map_from_json_text(kinema::mocap::bone_map_to_json_text(*map, skeleton), skeleton);
  if (!again || again->joint != map->joint) __builtin_trap();  // what is written reads back the same
  (void)kinema::mocap::guess_bone_map(skeleton);
}

// A glTF file's morph targets as blend shapes, evaluated with every weight at 0.5 (normals too).
void morph_all(const kinema::anim::GltfAnimations& file) {
  for (const auto& primitive : file.morph_primitives) {
    auto raw = kinema::morph::blend_shapes_from_gltf(primitive, "fuzz.gltf");
    if (!raw) continue;
    auto set = kinema::morph::BlendShapeSet::build(*raw);
    if (!set) continue;
    std::vector<float> weights(set->shape_count(), 0.5F), positions(3 * set->vertex_count()), normals(positions.size());
    set->evaluate(weights, positions, normals);
  }
}

// A Live Link Face CSV read, written and read again: the same take.
void read_live_link(std::string_view text) {
  auto take = kinema::morph::parse_live_link_csv(text, "fuzz.csv");
  if (!take) return;
  auto again = kinema::morph::parse_live_link_csv(kinema::morph::live_link_csv_text(*take), "again.csv");
  if (!again || again->values != take->values || again->timecodes != take->timecodes) __builtin_trap();
}

// A marker file (CSV or JSON) read, written in both forms and read again: the same track.
void read_markers(std::string_view text, bool csv) {
  using namespace kinema::morph;
  auto track = csv ? parse_marker_csv(text, "fuzz.csv") : parse_marker_json(text, "fuzz.json");
  if (!track) return;
  for (const bool as_csv : {true, false}) {
    auto again = as_csv ? parse_marker_csv(marker_csv_text(*track), "again.csv") : parse_marker_json(marker_json_text(*track), "again.json");
    if (!again || again->names != track->names || again->times != track->times || again->present != track->present ||
        again->positions != track->positions) {
      __builtin_trap();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0] % 9;
  std::span<const std::uint8_t> file(data + 1, size - 1);
  if (kind == 7 || kind == 8) {
    read_markers(std::string_view(reinterpret_cast<const char*>(file.data()), file.size()), kind == 7);
  } else if (kind == 6) {
    read_live_link(std::string_view(reinterpret_cast<const char*>(file.data()), file.size()));
  } else if (kind == 5) {
    read_bone_map(std::string_view(reinterpret_cast<const char*>(file.data()), file.size()));
  } else if (kind == 4) {
    play_bvh(std::string_view(reinterpret_cast<const char*>(file.data()), file.size()));
  } else if (kind == 0) {
    auto clip = kinema::anim::clip_from_json_text(std::string_view(reinterpret_cast<const char*>(file.data()), file.size()));
    if (clip) {
      play(*clip);
      (void)kinema::anim::clip_to_json(*clip).dump();
    }
  } else if (kind == 3) {
    auto chain = kinema::skeleton::ik_chain_from_json_text(std::string_view(reinterpret_cast<const char*>(file.data()), file.size()));
    if (chain) {
      solve_every_way(*chain);
      solve_tree(*chain);
    }
  } else {
    auto gltf = kinema::anim::read_gltf_from_memory(kind == 1 ? "fuzz.gltf" : "fuzz.glb", file);
    if (gltf) {
      for (const auto& clip : gltf->clips) play(clip);
      std::vector<double> times = {0.0, 0.5, 1.0};
      (void)kinema::anim::sample_nodes(*gltf, times);
      pose_and_skin(*gltf);
      morph_all(*gltf);
    }
  }
  return 0;
}
