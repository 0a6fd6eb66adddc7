// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the motion capture module for the studio's mocap page (mocap.html): a BVH
// capture (its stick figure sampled at any time), a skinned glTF character, the two bone maps (each
// human bone's joint on either side, editable), and the capture retargeted onto the character and
// cleaned by mocap::retarget_motion (the same call as `kinema retarget`), with its foot contacts, the
// foot skate before and after removal, and the result exported as glTF or BVH.
// Files come in as Uint8Arrays (copied into wasm memory in one go); views go stale when wasm memory
// grows: use them at once.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/anim/gltf.h"
#include "kinema/mocap/bone_map.h"
#include "kinema/mocap/bvh.h"
#include "kinema/mocap/cleanup.h"
#include "kinema/mocap/retarget.h"
#include "kinema/mocap/retarget_motion.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/pose.h"
#include "kinema/skeleton/skin.h"
#include "views.h"

namespace kinema::web {
namespace {

using namespace kinema::mocap;


std::optional<HumanBone> bone_at(int b) {
  if (b < 0 || b >= static_cast<int>(kHumanBoneCount)) return std::nullopt;
  return static_cast<HumanBone>(b);
}

class MocapStudio {
 public:
  // --- the capture ---------------------------------------------------------------------------------
  /// Reads a BVH file's bytes; '' or the error ("walk.bvh:12:5: ..."). The character's motion is then
  /// stale until retarget().
  std::string load_capture(const std::string& name, const emscripten::val& bytes) {
    const std::vector<std::uint8_t> data = bytes_of(bytes);
    auto bvh = parse_bvh(std::string_view(reinterpret_cast<const char*>(data.data()), data.size()), name);
    if (!bvh) return bvh.error().message;
    auto capture = to_motion_capture(*bvh);
    if (!capture) return name + ": " + capture.error().message;
    retargeter_.reset();  // it points at the old skeleton
    capture_ = std::move(*capture);
    capture_name_ = name;
    capture_sampler_.emplace(capture_->skeleton, capture_->clip);
    capture_model_.resize(capture_->skeleton.joint_count());
    source_map_ = guess_bone_map(capture_->skeleton);
    return "";
  }
  bool has_capture() const { return capture_.has_value(); }
  int capture_joint_count() const { return capture_ ? static_cast<int>(capture_->skeleton.joint_count()) : 0; }
  std::string capture_joint_name(int j) const { return capture_->skeleton.names()[static_cast<std::size_t>(j)]; }
  int capture_parent(int j) const { return capture_->skeleton.parents()[static_cast<std::size_t>(j)]; }
  int capture_frame_count() const { return capture_ ? static_cast<int>(capture_->frame_count) : 0; }
  double capture_frame_time() const { return capture_ ? capture_->frame_time : 0.0; }
  double capture_duration() const { return capture_ ? capture_->clip.duration() : 0.0; }
  /// The capture's joints at time t (clamped to the clip), x, y, z per joint, in its own units.
  emscripten::val capture_positions(double t) {
    capture_sampler_->sample(t, capture_pose_);
    skeleton::local_to_model(capture_->skeleton, capture_pose_, capture_model_);
    return joint_positions_view(capture_model_, positions_);
  }

  // --- the character -------------------------------------------------------------------------------
  /// A .gltf's sidecar file (a .bin), before load_character().
  void add_character_file(const std::string& uri, const emscripten::val& bytes) { files_[uri] = bytes_of(bytes); }
  /// Reads a skinned .gltf or .glb; '' or the error. Its bone map is guessed.
  std::string load_character(const std::string& name, const emscripten::val& bytes) {
    auto file = anim::read_gltf_from_memory(name, bytes_of(bytes), files_);
    files_.clear();
    if (!file) return file.error().message;
    auto character = skeleton::character_from_gltf(*file, name);
    if (!character) return character.error().message;
    if (character->skins.empty()) return name + ": the file has no skin to retarget onto";
    retargeter_.reset();
    file_ = std::move(*file);
    character_ = std::move(*character);
    character_name_ = name;
    target_map_ = guess_bone_map(character_->skeleton);
    model_.resize(character_->skeleton.joint_count());
    pose_ = character_->skeleton.rest_pose();
    skeleton::local_to_model(character_->skeleton, pose_, model_);
    return "";
  }
  bool has_character() const { return character_.has_value(); }
  int character_joint_count() const { return character_ ? static_cast<int>(character_->skeleton.joint_count()) : 0; }
  std::string character_joint_name(int j) const { return character_->skeleton.names()[static_cast<std::size_t>(j)]; }
  int character_parent(int j) const { return character_->skeleton.parents()[static_cast<std::size_t>(j)]; }
  /// The character's skeleton joint built from glTF node n, or -1.
  int character_joint_of_node(int node) const { return character_ ? character_->skeleton.find_node(node) : -1; }

  // --- the bone maps -------------------------------------------------------------------------------
  int bone_count() const { return static_cast<int>(kHumanBoneCount); }
  std::string bone_name(int b) const { return bone_at(b) ? to_string(*bone_at(b)) : ""; }
  /// The joint the capture's (side 0) or the character's (side 1) map gives bone b, or -1.
  int mapped_joint(int side, int b) const { return bone_at(b) ? (side == 0 ? source_map_ : target_map_)[*bone_at(b)] : -1; }
  /// Maps bone b to joint j (-1: unmapped) on side 0 (capture) or 1 (character); false if j is not a joint.
  bool set_mapped_joint(int side, int b, int j) {
    const int joints = side == 0 ? capture_joint_count() : character_joint_count();
    if (!bone_at(b) || j < -1 || j >= joints) return false;
    (side == 0 ? source_map_ : target_map_).joint[static_cast<std::size_t>(b)] = j;
    return true;
  }
  /// Back to the guessed maps.
  void guess_maps() {
    if (capture_) source_map_ = guess_bone_map(capture_->skeleton);
    if (character_) target_map_ = guess_bone_map(character_->skeleton);
  }
  /// Side 0's or 1's map as a kinema-bone-map JSON file.
  std::string map_json(int side) const {
    if (side == 0) return capture_ ? bone_map_to_json_text(source_map_, capture_->skeleton) : "";
    return character_ ? bone_map_to_json_text(target_map_, character_->skeleton) : "";
  }
  /// Reads a kinema-bone-map JSON file onto side 0 or 1; '' or the error (the map stays as it was).
  std::string load_map(int side, const std::string& text) {
    const skeleton::Skeleton* s = side == 0 ? (capture_ ? &capture_->skeleton : nullptr) : (character_ ? &character_->skeleton : nullptr);
    if (s == nullptr) return side == 0 ? "open a capture first" : "open a character first";
    auto map = bone_map_from_json_text(text, *s);
    if (!map) return map.error().message;
    (side == 0 ? source_map_ : target_map_) = *map;
    return "";
  }

  // --- retargeting and clean-up --------------------------------------------------------------------
  /// What retarget() does: the hips travel or stay in place, rest poses aligned, hands and feet by
  /// two-bone IK, a low-pass cutoff (Hz, 0: none), foot-skate removal, the frames a second.
  void set_options(bool root_motion, bool align_rest, bool limb_ik, double filter, bool fix_feet, double fps) {
    options_.root_motion = root_motion;
    options_.align_rest = align_rest;
    options_.limb_ik = limb_ik;
    cleanup_.filter = filter;
    cleanup_.fix_feet = fix_feet;
    fps_ = fps;
  }
  /// Retargets the capture onto the character with the maps and options; '' or the error (the last
  /// motion stays).
  std::string retarget() {
    if (!capture_ || !character_) return "open a capture and a character first";
    if (!(fps_ > 0.0 && fps_ <= 1000.0)) return "frames a second: expected above 0 and at most 1000";
    auto r = Retargeter::build(capture_->skeleton, source_map_, character_->skeleton, target_map_, options_);
    if (!r) return r.error().message;
    auto motion = retarget_motion(*r, capture_->clip, target_map_, 1.0 / fps_, cleanup_);
    if (!motion) return motion.error().message;
    auto clip = anim::Clip::build(to_raw_clip(character_->skeleton, motion->poses));
    if (!clip) return clip.error().message;
    retargeter_ = std::move(*r);
    motion_ = std::move(*motion);
    clip_ = std::move(*clip);
    sampler_.emplace(character_->skeleton, clip_);
    // Each foot's ankle, every frame (for the contacts drawn on the floor and the live skate).
    ankles_[0].clear();
    ankles_[1].clear();
    std::vector<glm::mat4> model(character_->skeleton.joint_count());
    const int feet[2] = {target_map_[HumanBone::LeftFoot], target_map_[HumanBone::RightFoot]};
    for (const skeleton::Pose& p : motion_.poses.frames) {
      skeleton::local_to_model(character_->skeleton, p, model);
      for (int k = 0; k < 2; ++k) {
        const glm::vec3 a = feet[k] >= 0 ? skeleton::model_position(model, feet[k]) : glm::vec3(0.0F);
        ankles_[k].insert(ankles_[k].end(), {a.x, a.y, a.z});
      }
    }
    return "";
  }
  bool has_motion() const { return sampler_.has_value(); }
  int frame_count() const { return static_cast<int>(motion_.poses.frames.size()); }
  double frame_time() const { return motion_.poses.frame_time; }
  double duration() const { return clip_.duration(); }
  float scale() const { return retargeter_ ? retargeter_->scale() : 1.0F; }
  int bones_retargeted() const { return retargeter_ ? static_cast<int>(retargeter_->bones().size()) : 0; }
  float skate_before() const { return motion_.skate_before; }
  float skate_after() const { return motion_.skate_after; }
  float ground() const { return motion_.contacts.ground; }
  /// Foot k's (0 left, 1 right) contacts, one byte per frame (1: planted); null without feet.
  emscripten::val contacts(int k) const {
    if (motion_.contacts.on.size() != 2) return emscripten::val::null();
    const auto& on = motion_.contacts.on[static_cast<std::size_t>(k)];
    return emscripten::val(emscripten::typed_memory_view(on.size(), reinterpret_cast<const std::uint8_t*>(on.data())));
  }
  /// Foot k's ankle every frame, x, y, z per frame (the character's model space).
  emscripten::val ankles(int k) const {
    const auto& a = ankles_[static_cast<std::size_t>(k) & 1U];
    return float_view(a.data(), a.size());
  }
  /// How far each foot's ankle has slid over the ground (x, z) since its contact began, at frame f
  /// (0 when the foot is up): the skate shown live. [left, right].
  emscripten::val skate_at(int f) {
    scratch_.assign(2, 0.0F);
    if (motion_.contacts.on.size() != 2 || f < 0 || f >= frame_count()) return float_view(scratch_.data(), 2);
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& on = motion_.contacts.on[k];
      auto start = static_cast<std::size_t>(f);
      if (on[start] == 0) continue;
      while (start > 0 && on[start - 1] != 0) --start;
      const float* now = &ankles_[k][3 * static_cast<std::size_t>(f)];
      const float* then = &ankles_[k][3 * start];
      scratch_[k] = std::hypot(now[0] - then[0], now[2] - then[2]);
    }
    return float_view(scratch_.data(), 2);
  }

  /// The character's pose at time t (clamped to the motion); without a motion, the rest pose.
  void update(double t) {
    if (!character_) return;
    if (sampler_) {
      sampler_->sample(t, pose_);
    } else {
      pose_ = character_->skeleton.rest_pose();
    }
    skeleton::local_to_model(character_->skeleton, pose_, model_);
  }
  /// The character's joints, x, y, z per joint (model space).
  emscripten::val character_positions() { return joint_positions_view(model_, positions_); }
  /// glTF skin s's skinning matrices, 16 floats per joint of the skin, in its order (what three.js's
  /// Skeleton.boneMatrices holds); null for a skin no mesh uses.
  emscripten::val skin_matrices(int s) { return character_ ? skin_matrices_view(*character_, s, model_, matrices_) : emscripten::val::null(); }

  // --- export --------------------------------------------------------------------------------------
  /// The character with the motion as its one animation, "retargeted", as .glb bytes (what
  /// `kinema retarget` writes); null on error (see error()).
  emscripten::val export_glb() {
    error_.clear();
    if (!sampler_) {
      error_ = "retarget first";
      return emscripten::val::null();
    }
    anim::GltfAnimations file = file_;
    anim::RawClip clip = to_raw_clip(character_->skeleton, motion_.poses);
    clip.name = "retargeted";
    file.clips.assign(1, std::move(clip));
    auto bytes = anim::gltf_bytes(file, {60.0, true});
    if (!bytes) {
      error_ = bytes.error().message;
      return emscripten::val::null();
    }
    export_ = std::move(*bytes);
    return emscripten::val(emscripten::typed_memory_view(export_.size(), reinterpret_cast<const std::uint8_t*>(export_.data())));
  }
  /// The motion on the character's skeleton as BVH text; '' on error (see error()).
  std::string export_bvh() {
    error_.clear();
    if (!sampler_) {
      error_ = "retarget first";
      return "";
    }
    BvhWriteOptions options;
    options.frame_time = motion_.poses.frame_time;
    auto text = write_bvh(character_->skeleton, clip_, options);
    if (!text) {
      error_ = text.error().message;
      return "";
    }
    return text->text;
  }
  std::string error() const { return error_; }

 private:
  std::optional<MotionCapture> capture_;
  std::string capture_name_;
  std::optional<skeleton::ClipSampler> capture_sampler_;
  skeleton::Pose capture_pose_;
  std::vector<glm::mat4> capture_model_;
  BoneMap source_map_, target_map_;

  std::map<std::string, std::vector<std::uint8_t>> files_;
  anim::GltfAnimations file_;
  std::optional<skeleton::Character> character_;
  std::string character_name_;

  RetargetOptions options_;
  MotionCleanup cleanup_;
  double fps_ = 30.0;
  std::optional<Retargeter> retargeter_;
  RetargetedMotion motion_;
  anim::Clip clip_;
  std::optional<skeleton::ClipSampler> sampler_;
  std::vector<float> ankles_[2];

  skeleton::Pose pose_;
  std::vector<glm::mat4> model_, matrices_;
  std::vector<float> positions_, scratch_;
  std::string export_, error_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_mocap) {
  emscripten::class_<MocapStudio>("MocapStudio")
      .constructor<>()
      .function("loadCapture", &MocapStudio::load_capture)
      .function("hasCapture", &MocapStudio::has_capture)
      .function("captureJointCount", &MocapStudio::capture_joint_count)
      .function("captureJointName", &MocapStudio::capture_joint_name)
      .function("captureParent", &MocapStudio::capture_parent)
      .function("captureFrameCount", &MocapStudio::capture_frame_count)
      .function("captureFrameTime", &MocapStudio::capture_frame_time)
      .function("captureDuration", &MocapStudio::capture_duration)
      .function("capturePositions", &MocapStudio::capture_positions)
      .function("addCharacterFile", &MocapStudio::add_character_file)
      .function("loadCharacter", &MocapStudio::load_character)
      .function("hasCharacter", &MocapStudio::has_character)
      .function("characterJointCount", &MocapStudio::character_joint_count)
      .function("characterJointName", &MocapStudio::character_joint_name)
      .function("characterParent", &MocapStudio::character_parent)
      .function("characterJointOfNode", &MocapStudio::character_joint_of_node)
      .function("boneCount", &MocapStudio::bone_count)
      .function("boneName", &MocapStudio::bone_name)
      .function("mappedJoint", &MocapStudio::mapped_joint)
      .function("setMappedJoint", &MocapStudio::set_mapped_joint)
      .function("guessMaps", &MocapStudio::guess_maps)
      .function("mapJson", &MocapStudio::map_json)
      .function("loadMap", &MocapStudio::load_map)
      .function("setOptions", &MocapStudio::set_options)
      .function("retarget", &MocapStudio::retarget)
      .function("hasMotion", &MocapStudio::has_motion)
      .function("frameCount", &MocapStudio::frame_count)
      .function("frameTime", &MocapStudio::frame_time)
      .function("duration", &MocapStudio::duration)
      .function("scale", &MocapStudio::scale)
      .function("bonesRetargeted", &MocapStudio::bones_retargeted)
      .function("skateBefore", &MocapStudio::skate_before)
      .function("skateAfter", &MocapStudio::skate_after)
      .function("ground", &MocapStudio::ground)
      .function("contacts", &MocapStudio::contacts)
      .function("ankles", &MocapStudio::ankles)
      .function("skateAt", &MocapStudio::skate_at)
      .function("update", &MocapStudio::update)
      .function("characterPositions", &MocapStudio::character_positions)
      .function("skinMatrices", &MocapStudio::skin_matrices)
      .function("exportGlb", &MocapStudio::export_glb)
      .function("exportBvh", &MocapStudio::export_bvh)
      .function("error", &MocapStudio::error);
}

}  // namespace kinema::web
