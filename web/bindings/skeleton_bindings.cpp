// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the skeleton module for the studio's IK page (ik.html).
//   - IkRig: a chain or tree from an IK chain file (docs/schema/ik-chain.schema.json), its pose, targets
//     per end effector, and one solve by any solver from the current pose (so that a dragged target
//     moves the chain continuously). Joint positions and model matrices come back as Float32Array views.
//   - Figure: a skinned glTF character: a clip sampled into a pose, the feet planted on a rippled
//     ground, the head turned towards a point, a wrist twisted, and per skin the skinning matrices
//     (joint world x inverse bind, the order of the glTF skin's joints: what three.js's
//     Skeleton.boneMatrices holds) for GPU skinning, or the vertices skinned by Kinema itself.
// Views go stale when wasm memory grows: use them at once.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/ik_aim.h"
#include "kinema/skeleton/ik_chain_file.h"
#include "kinema/skeleton/ik_recipes.h"
#include "kinema/skeleton/ik_solvers.h"
#include "kinema/skeleton/pose.h"
#include "views.h"

namespace kinema::web {
namespace {

using namespace kinema::skeleton;


class IkRig {
 public:
  /// Reads an IK chain file's text; '' or the error (the previous rig stays).
  std::string load(const std::string& text) {
    auto file = ik_chain_from_json_text(text);
    if (!file) return file.error().message;
    if (file->paths.empty()) return "the file has no end effector (a joint with a parent and no children)";
    for (std::size_t k = 0; k < file->paths.size(); ++k) {
      if (auto ok = validate_chain(file->skeleton, file->chain(k)); !ok) return ok.error().message;
    }
    file_ = std::move(*file);
    goals_.assign(file_.paths.size(), IkGoal());
    model_.resize(file_.skeleton.joint_count());
    reset();
    for (std::size_t k = 0; k < goals_.size(); ++k) goals_[k].position = glm::vec3(model_[static_cast<std::size_t>(file_.paths[k].back())][3]);
    return "";
  }
  int joint_count() const { return static_cast<int>(file_.skeleton.joint_count()); }
  std::string joint_name(int j) const { return file_.skeleton.names()[static_cast<std::size_t>(j)]; }
  int parent(int j) const { return file_.skeleton.parents()[static_cast<std::size_t>(j)]; }
  int effector_count() const { return static_cast<int>(file_.paths.size()); }
  int effector_joint(int k) const { return file_.paths[static_cast<std::size_t>(k)].back(); }
  /// The chain's length from the root to effector k (metres).
  float reach(int k) const {
    const auto& path = file_.paths[static_cast<std::size_t>(k)];
    float sum = 0.0F;
    for (std::size_t i = 1; i < path.size(); ++i) sum += glm::length(file_.skeleton.rest_pose().translation[static_cast<std::size_t>(path[i])]);
    return sum;
  }

  void set_target(int k, float x, float y, float z) { goals_[static_cast<std::size_t>(k)].position = glm::vec3(x, y, z); }
  void set_orientation(int k, float x, float y, float z, float w) {
    goals_[static_cast<std::size_t>(k)].orientation = glm::normalize(glm::quat(w, x, y, z));
  }
  void clear_orientation(int k) { goals_[static_cast<std::size_t>(k)].orientation.reset(); }

  /// Back to the rest pose.
  void reset() {
    pose_ = file_.skeleton.rest_pose();
    local_to_model(file_.skeleton, pose_, model_);
  }
  /// Forward kinematics: joint j's local rotation (clamped to its limit).
  void set_rotation(int j, float x, float y, float z, float w) {
    const auto i = static_cast<std::size_t>(j);
    pose_.rotation[i] = clamp_to_limit(file_.limits[i], file_.skeleton.rest_pose().rotation[i], glm::normalize(glm::quat(w, x, y, z)));
    local_to_model(file_.skeleton, pose_, model_);
  }
  /// Joint j's local rotation [x, y, z, w].
  emscripten::val rotation(int j) {
    const glm::quat& q = pose_.rotation[static_cast<std::size_t>(j)];
    scratch_ = {q.x, q.y, q.z, q.w};
    return float_view(scratch_.data(), 4);
  }

  /// One solve from the current pose towards the targets: '' or what is wrong with the request.
  std::string solve(const std::string& solver, float tolerance, int max_iterations) {
    auto r = run(solver, settings_of(tolerance, max_iterations), pose_, model_);
    if (!r) return r.error().message;
    last_ = *r;
    return "";
  }
  bool reached() const { return last_.reached; }
  int iterations() const { return last_.iterations; }
  float error() const { return last_.error; }
  float angular_error() const { return last_.angular_error; }
  /// Microseconds per solve from the current pose (which is left as it was), the median of `repeats`
  /// batches of solves long enough for the clock; -1 for a bad request.
  double time_solve(const std::string& solver, float tolerance, int max_iterations, int repeats) {
    const IkSettings settings = settings_of(tolerance, max_iterations);
    std::vector<double> batches;
    Pose pose;
    std::vector<glm::mat4> model;
    for (int b = 0; b < std::max(repeats, 1); ++b) {
      int n = 0;
      const auto t0 = std::chrono::steady_clock::now();
      double elapsed = 0.0;
      do {
        pose = pose_;
        model = model_;
        if (!run(solver, settings, pose, model)) return -1.0;
        ++n;
        elapsed = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      } while (elapsed < 500.0 && n < 100000);
      batches.push_back(elapsed / n);
    }
    std::sort(batches.begin(), batches.end());
    return batches[batches.size() / 2];
  }

  /// Model-space joint positions, x, y, z per joint.
  emscripten::val positions() { return joint_positions_view(model_, positions_); }
  /// Model matrices, 16 floats (column major) per joint.
  emscripten::val matrices() { return float_view(&model_[0][0][0], 16 * model_.size()); }
  /// Joint j's limit: kind (0 free, 1 hinge, 2 ball), axis xyz, up xyz, min, max, swing x y, twist
  /// min max, stiffness.
  emscripten::val limit(int j) {
    const JointLimit& l = file_.limits[static_cast<std::size_t>(j)];
    scratch_ = {static_cast<float>(l.kind), l.axis.x, l.axis.y, l.axis.z, l.up.x, l.up.y, l.up.z, l.min, l.max,
                l.swing.x, l.swing.y, l.twist_min, l.twist_max, l.stiffness};
    return float_view(scratch_.data(), scratch_.size());
  }
  /// The model rotation of joint j's rest frame (its parent's model rotation times its rest
  /// rotation), [x, y, z, w]: where its limit's axes are.
  emscripten::val limit_frame(int j) {
    const auto i = static_cast<std::size_t>(j);
    const int p = file_.skeleton.parents()[i];
    const glm::quat q = (p < 0 ? glm::quat(1, 0, 0, 0) : model_rotation(model_, p)) * file_.skeleton.rest_pose().rotation[i];
    scratch_ = {q.x, q.y, q.z, q.w};
    return float_view(scratch_.data(), 4);
  }

 private:
  static IkSettings settings_of(float tolerance, int max_iterations) {
    IkSettings settings;
    settings.tolerance = tolerance;
    settings.max_iterations = max_iterations;
    return settings;
  }

  Result<IkResult> run(const std::string& solver, const IkSettings& settings, Pose& pose, std::vector<glm::mat4>& model) const {
    std::vector<IkEffector> all;
    for (std::size_t k = 0; k < file_.paths.size(); ++k) all.push_back({file_.chain(k), goals_[k], 1.0F});
    return solve_ik(solver, file_.skeleton, all, settings, pose, model);
  }

  IkChainFile file_;
  std::vector<IkGoal> goals_;
  Pose pose_;
  std::vector<glm::mat4> model_;
  IkResult last_;
  std::vector<float> positions_, scratch_;
};

/// The ripples the studio's character walks on: amplitude x sin(2 pi x / wavelength) x cos(2 pi z /
/// wavelength), plus a tilt (a slope along x). One definition for the probe and the drawn mesh.
struct Ground {
  float amplitude = 0.0F, wavelength = 1.0F, tilt = 0.0F;
  float height(float x, float z) const {
    const float k = 6.28318531F / wavelength;
    return amplitude * std::sin(k * x) * std::cos(k * z) + tilt * x;
  }
  glm::vec3 normal(float x, float z) const {
    const float k = 6.28318531F / wavelength;
    const float dx = amplitude * k * std::cos(k * x) * std::cos(k * z) + tilt;
    const float dz = -amplitude * k * std::sin(k * x) * std::sin(k * z);
    return glm::normalize(glm::vec3(-dx, 1.0F, -dz));
  }
};

class Figure {
 public:
  /// A .gltf's sidecar file (a .bin), before load().
  void add_file(const std::string& uri, const emscripten::val& bytes) { files_[uri] = bytes_of(bytes); }
  /// Reads a skinned .gltf or .glb; '' or the error.
  std::string load(const std::string& name, const emscripten::val& bytes) {
    const auto data = bytes_of(bytes);
    auto file = anim::read_gltf_from_memory(name, data, files_);
    files_.clear();
    if (!file) return file.error().message;
    auto character = character_from_gltf(*file, name);
    if (!character) return character.error().message;
    if (character->skins.empty()) return name + ": the file has no skin";
    c_ = std::move(*character);
    samplers_.clear();
    for (const anim::Clip& clip : c_.clips) samplers_.emplace_back(c_.skeleton, clip);
    model_.resize(c_.skeleton.joint_count());
    pose_ = c_.skeleton.rest_pose();
    local_to_model(c_.skeleton, pose_, model_);
    find_rig();  // on the rest pose's model matrices
    return "";
  }
  int clip_count() const { return static_cast<int>(c_.clips.size()); }
  std::string clip_name(int i) const { return c_.clips[static_cast<std::size_t>(i)].name(); }
  double duration(int i) const { return c_.clips[static_cast<std::size_t>(i)].duration(); }
  int skin_count() const { return static_cast<int>(c_.skins.size()); }
  int skin_joint_count(int s) const { return static_cast<int>(c_.skins[static_cast<std::size_t>(s)].joints.size()); }
  /// What the recipes found by joint name: "legs", "head", "arm", comma-separated.
  std::string rig() const {
    std::string out;
    if (legs_.size() == 2) out += "legs";
    if (!spine_.empty()) out += out.empty() ? "head" : ",head";
    if (wrist_ >= 0) out += out.empty() ? "arm" : ",arm";
    return out;
  }

  /// Where the figure faces (model space, horizontal): where its toes point.
  emscripten::val facing() {
    glm::vec3 f(knee_pole_.x, 0.0F, knee_pole_.z);
    f = glm::length(f) > 1e-5F ? glm::normalize(f) : glm::vec3(0, 0, 1);
    scratch_ = {f.x, f.y, f.z};
    return float_view(scratch_.data(), 3);
  }

  void set_ground(float amplitude, float wavelength, float tilt) { ground_ = {amplitude, std::max(wavelength, 0.05F), tilt}; }
  float ground_height(float x, float z) const { return ground_.height(x, z); }
  void set_look_target(float x, float y, float z) { look_ = glm::vec3(x, y, z); }
  void set_wrist_twist(float radians) { twist_ = radians; }

  /// The pose at time t of clip `clip` (-1: the rest pose), then the recipes asked for.
  void update(int clip, double t, bool plant, bool look) {
    if (clip >= 0 && static_cast<std::size_t>(clip) < samplers_.size()) {
      const double d = c_.clips[static_cast<std::size_t>(clip)].duration();
      samplers_[static_cast<std::size_t>(clip)].sample(d > 0.0 ? t - d * std::floor(t / d) : 0.0, pose_);
    } else {
      pose_ = c_.skeleton.rest_pose();
    }
    if (wrist_ >= 0 && twist_ != 0.0F) {
      // About the forearm: the wrist's rest offset from the elbow, in the elbow's frame.
      const auto w = static_cast<std::size_t>(wrist_);
      const glm::vec3 along = c_.skeleton.rest_pose().translation[w];
      if (glm::length(along) > 0.0F) pose_.rotation[w] = glm::normalize(glm::angleAxis(twist_, glm::normalize(along)) * pose_.rotation[w]);
    }
    local_to_model(c_.skeleton, pose_, model_);
    feet_ = IkResult{};
    if (plant && legs_.size() == 2) {
      FootPlanting planting;
      planting.pelvis = pelvis_;
      planting.legs = legs_;
      planting.knee_pole = knee_pole_;
      const Ground g = ground_;
      feet_ = plant_feet(c_.skeleton, planting, [g](float x, float z) { return std::optional<GroundHit>(GroundHit{g.height(x, z), g.normal(x, z)}); },
                         pose_, model_);
    }
    head_ = IkResult{};
    if (look && !spine_.empty()) {
      AimSettings aim = aim_;
      aim.weights = weights_;
      head_ = solve_aim(c_.skeleton, IkChain(spine_), look_, aim, pose_, model_);
    }
  }
  bool feet_reached() const { return feet_.reached; }
  float feet_error() const { return feet_.error; }
  float head_angular_error() const { return head_.angular_error; }
  /// Each leg's ankle height above the ground under it (planted, the clip's ankle height above y = 0),
  /// for the tests.
  emscripten::val ankle_heights() {
    scratch_.clear();
    for (const auto& leg : legs_) {
      const glm::vec3 a(model_[static_cast<std::size_t>(leg[2])][3]);
      scratch_.push_back(a.y - ground_.height(a.x, a.z));
    }
    return float_view(scratch_.data(), scratch_.size());
  }

  /// Skin s's skinning matrices, 16 floats per joint of the glTF skin, in its order.
  emscripten::val skin_matrices(int s) { return skin_matrices_view(c_, s, model_, matrices_); }
  int mesh_count() const { return static_cast<int>(c_.meshes.size()); }
  int mesh_vertex_count(int m) const { return static_cast<int>(c_.meshes[static_cast<std::size_t>(m)].skin.vertex_count()); }
  int mesh_node(int m) const { return c_.meshes[static_cast<std::size_t>(m)].node; }
  /// Mesh m's vertices skinned by Kinema (world space), "linear" or "dual-quaternion": x, y, z per vertex.
  emscripten::val skinned_positions(int m, const std::string& method) {
    const CharacterMesh& mesh = c_.meshes[static_cast<std::size_t>(m)];
    std::vector<glm::mat4> matrices(mesh.skin.joint_count());
    skinning_matrices(mesh.skin, model_, matrices);
    positions_.resize(3 * mesh.skin.vertex_count());
    skin_vertices(mesh.skin, method == "dual-quaternion" ? SkinningMethod::DualQuaternionKavan2007 : SkinningMethod::LinearBlend, matrices,
                  positions_);
    return float_view(positions_.data(), positions_.size());
  }
  /// World joint positions, x, y, z per skeleton joint.
  emscripten::val joint_positions() { return joint_positions_view(model_, positions_); }

 private:
  int find_suffix(const std::string& suffix) const {
    const auto names = c_.skeleton.names();
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (names[j].size() >= suffix.size() && names[j].compare(names[j].size() - suffix.size(), suffix.size(), suffix) == 0) return static_cast<int>(j);
    }
    return -1;
  }
  // The glTF sample figures' names (CesiumMan, RiggedFigure): leg_joint_{L,R}_{1,2,3} (hip, knee,
  // ankle), torso_joint_{1,2,3} and neck_joint_{1,2} (the spine to the head), arm_joint_L_* (the
  // last of them the wrist). model_ must hold the rest pose's matrices.
  void find_rig() {
    const auto at = [&](int j) { return glm::vec3(model_[static_cast<std::size_t>(j)][3]); };
    legs_.clear();
    spine_.clear();
    weights_.clear();
    wrist_ = -1;
    for (const char* side : {"L", "R"}) {
      std::array<int, 3> leg{};
      bool found = true;
      for (int k = 0; k < 3; ++k) {
        std::string suffix = "leg_joint_";
        suffix += side;
        suffix += "_";
        suffix += std::to_string(k + 1);
        leg[static_cast<std::size_t>(k)] = find_suffix(suffix);
        found = found && leg[static_cast<std::size_t>(k)] >= 0;
      }
      if (found) legs_.push_back(leg);
    }
    const int pelvis = find_suffix("torso_joint_1");
    if (legs_.size() == 2 && pelvis >= 0) {
      pelvis_ = pelvis;
      // The figure faces where its toes point from its ankles (leg_joint_L_5 from leg_joint_L_3), and
      // its knees bend that way; without toes, the way its rest knee stands off the hip-ankle line.
      const glm::vec3 hip = at(legs_[0][0]), knee = at(legs_[0][1]), ankle = at(legs_[0][2]);
      const int toe = find_suffix("leg_joint_L_5");
      glm::vec3 forward = toe >= 0 ? at(toe) - ankle : glm::vec3(0.0F);
      forward.y = 0.0F;
      if (glm::length(forward) < 1e-5F) {
        const glm::vec3 n = glm::normalize(ankle - hip);
        forward = (knee - hip) - glm::dot(knee - hip, n) * n;
      }
      knee_pole_ = glm::length(forward) > 1e-5F ? glm::normalize(forward) : glm::vec3(0, 0, 1);
    } else {
      legs_.clear();
    }
    const int head = find_suffix("neck_joint_2");
    const int spine_start = find_suffix("torso_joint_2");
    if (head >= 0 && spine_start >= 0) {
      for (int j = head; j >= 0; j = c_.skeleton.parents()[static_cast<std::size_t>(j)]) {
        spine_.insert(spine_.begin(), j);
        if (j == spine_start) break;
      }
      if (spine_.front() != spine_start) spine_.clear();
    }
    if (!spine_.empty()) {
      // The head looks along the figure's facing (the knees' side), its up along +y.
      const glm::quat rest = model_rotation(model_, spine_.back());
      aim_.forward = glm::inverse(rest) * knee_pole_;
      aim_.up = glm::inverse(rest) * glm::vec3(0, 1, 0);
      aim_.pole = glm::vec3(0, 1, 0);
      for (std::size_t k = 0; k < spine_.size(); ++k) {
        weights_.push_back(k + 1 == spine_.size() ? 1.0F : 0.15F + 0.35F * static_cast<float>(k) / static_cast<float>(spine_.size()));
      }
    }
    for (std::size_t j = 0; j < c_.skeleton.joint_count(); ++j) {
      if (c_.skeleton.names()[j].find("arm_joint_L") != std::string::npos) wrist_ = static_cast<int>(j);
    }
  }

  Character c_;
  std::map<std::string, std::vector<std::uint8_t>> files_;
  std::vector<ClipSampler> samplers_;
  Pose pose_;
  std::vector<glm::mat4> model_, matrices_;
  std::vector<std::array<int, 3>> legs_;
  int pelvis_ = 0;
  glm::vec3 knee_pole_{0, 0, 1};
  std::vector<int> spine_;
  std::vector<float> weights_;
  AimSettings aim_;
  int wrist_ = -1;
  float twist_ = 0.0F;
  Ground ground_;
  glm::vec3 look_{0, 1.5F, 2};
  IkResult feet_, head_;
  std::vector<float> positions_, scratch_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_skeleton) {
  using emscripten::class_;
  class_<IkRig>("IkRig")
      .constructor<>()
      .function("load", &IkRig::load)
      .function("jointCount", &IkRig::joint_count)
      .function("jointName", &IkRig::joint_name)
      .function("parent", &IkRig::parent)
      .function("effectorCount", &IkRig::effector_count)
      .function("effectorJoint", &IkRig::effector_joint)
      .function("reach", &IkRig::reach)
      .function("setTarget", &IkRig::set_target)
      .function("setOrientation", &IkRig::set_orientation)
      .function("clearOrientation", &IkRig::clear_orientation)
      .function("reset", &IkRig::reset)
      .function("setRotation", &IkRig::set_rotation)
      .function("rotation", &IkRig::rotation)
      .function("solve", &IkRig::solve)
      .function("reached", &IkRig::reached)
      .function("iterations", &IkRig::iterations)
      .function("error", &IkRig::error)
      .function("angularError", &IkRig::angular_error)
      .function("timeSolve", &IkRig::time_solve)
      .function("positions", &IkRig::positions)
      .function("matrices", &IkRig::matrices)
      .function("limit", &IkRig::limit)
      .function("limitFrame", &IkRig::limit_frame);
  class_<Figure>("Figure")
      .constructor<>()
      .function("addFile", &Figure::add_file)
      .function("load", &Figure::load)
      .function("clipCount", &Figure::clip_count)
      .function("clipName", &Figure::clip_name)
      .function("duration", &Figure::duration)
      .function("skinCount", &Figure::skin_count)
      .function("skinJointCount", &Figure::skin_joint_count)
      .function("rig", &Figure::rig)
      .function("facing", &Figure::facing)
      .function("setGround", &Figure::set_ground)
      .function("groundHeight", &Figure::ground_height)
      .function("setLookTarget", &Figure::set_look_target)
      .function("setWristTwist", &Figure::set_wrist_twist)
      .function("update", &Figure::update)
      .function("feetReached", &Figure::feet_reached)
      .function("feetError", &Figure::feet_error)
      .function("headAngularError", &Figure::head_angular_error)
      .function("ankleHeights", &Figure::ankle_heights)
      .function("skinMatrices", &Figure::skin_matrices)
      .function("meshCount", &Figure::mesh_count)
      .function("meshVertexCount", &Figure::mesh_vertex_count)
      .function("meshNode", &Figure::mesh_node)
      .function("skinnedPositions", &Figure::skinned_positions)
      .function("jointPositions", &Figure::joint_positions);
}

}  // namespace kinema::web
