// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/bone_map.h"

#include <algorithm>
#include <cctype>
#include <vector>

#include "core/json_fields.h"
#include "kinema/core/file.h"

namespace kinema::mocap {
namespace {

using HB = HumanBone;

constexpr const char* kNames[kHumanBoneCount] = {
    "hips",          "spine",         "chest",         "upperChest",    "neck",          "head",
    "leftShoulder",  "leftUpperArm",  "leftLowerArm",  "leftHand",      "rightShoulder", "rightUpperArm",
    "rightLowerArm", "rightHand",     "leftUpperLeg",  "leftLowerLeg",  "leftFoot",      "leftToes",
    "rightUpperLeg", "rightLowerLeg", "rightFoot",     "rightToes"};

constexpr BoneName kCmu[] = {
    {HB::Hips, "Hips"},           {HB::Spine, "LowerBack"},         {HB::Chest, "Spine"},           {HB::UpperChest, "Spine1"},
    {HB::Neck, "Neck"},           {HB::Head, "Head"},               {HB::LeftShoulder, "LeftShoulder"}, {HB::LeftUpperArm, "LeftArm"},
    {HB::LeftLowerArm, "LeftForeArm"}, {HB::LeftHand, "LeftHand"},  {HB::RightShoulder, "RightShoulder"}, {HB::RightUpperArm, "RightArm"},
    {HB::RightLowerArm, "RightForeArm"}, {HB::RightHand, "RightHand"}, {HB::LeftUpperLeg, "LeftUpLeg"}, {HB::LeftLowerLeg, "LeftLeg"},
    {HB::LeftFoot, "LeftFoot"},   {HB::LeftToes, "LeftToeBase"},    {HB::RightUpperLeg, "RightUpLeg"}, {HB::RightLowerLeg, "RightLeg"},
    {HB::RightFoot, "RightFoot"}, {HB::RightToes, "RightToeBase"}};

constexpr BoneName kMixamo[] = {
    {HB::Hips, "mixamorig:Hips"},           {HB::Spine, "mixamorig:Spine"},           {HB::Chest, "mixamorig:Spine1"},
    {HB::UpperChest, "mixamorig:Spine2"},   {HB::Neck, "mixamorig:Neck"},             {HB::Head, "mixamorig:Head"},
    {HB::LeftShoulder, "mixamorig:LeftShoulder"}, {HB::LeftUpperArm, "mixamorig:LeftArm"}, {HB::LeftLowerArm, "mixamorig:LeftForeArm"},
    {HB::LeftHand, "mixamorig:LeftHand"},   {HB::RightShoulder, "mixamorig:RightShoulder"}, {HB::RightUpperArm, "mixamorig:RightArm"},
    {HB::RightLowerArm, "mixamorig:RightForeArm"}, {HB::RightHand, "mixamorig:RightHand"}, {HB::LeftUpperLeg, "mixamorig:LeftUpLeg"},
    {HB::LeftLowerLeg, "mixamorig:LeftLeg"}, {HB::LeftFoot, "mixamorig:LeftFoot"},    {HB::LeftToes, "mixamorig:LeftToeBase"},
    {HB::RightUpperLeg, "mixamorig:RightUpLeg"}, {HB::RightLowerLeg, "mixamorig:RightLeg"}, {HB::RightFoot, "mixamorig:RightFoot"},
    {HB::RightToes, "mixamorig:RightToeBase"}};

constexpr BoneName kVrm[] = {
    {HB::Hips, "hips"},           {HB::Spine, "spine"},           {HB::Chest, "chest"},           {HB::UpperChest, "upperChest"},
    {HB::Neck, "neck"},           {HB::Head, "head"},             {HB::LeftShoulder, "leftShoulder"}, {HB::LeftUpperArm, "leftUpperArm"},
    {HB::LeftLowerArm, "leftLowerArm"}, {HB::LeftHand, "leftHand"}, {HB::RightShoulder, "rightShoulder"}, {HB::RightUpperArm, "rightUpperArm"},
    {HB::RightLowerArm, "rightLowerArm"}, {HB::RightHand, "rightHand"}, {HB::LeftUpperLeg, "leftUpperLeg"}, {HB::LeftLowerLeg, "leftLowerLeg"},
    {HB::LeftFoot, "leftFoot"},   {HB::LeftToes, "leftToes"},     {HB::RightUpperLeg, "rightUpperLeg"}, {HB::RightLowerLeg, "rightLowerLeg"},
    {HB::RightFoot, "rightFoot"}, {HB::RightToes, "rightToes"}};

// A joint name's words, lower case: "mixamorig:LeftForeArm" -> mixamorig, left, fore, arm;
// "leg_joint_L_1" -> leg, joint, l, 1; "thigh.R" -> thigh, r.
std::vector<std::string> words(std::string_view name) {
  std::vector<std::string> out;
  std::string w;
  const auto flush = [&] {
    if (!w.empty()) out.push_back(w);
    w.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    const bool upper = std::isupper(c) != 0;
    const bool digit = std::isdigit(c) != 0;
    if (!w.empty()) {
      const auto prev = static_cast<unsigned char>(w.back());
      const bool prev_digit = std::isdigit(prev) != 0;
      const bool prev_lower = std::islower(prev) != 0;
      if ((upper && prev_lower) || digit != prev_digit) flush();
    }
    w += static_cast<char>(std::tolower(c));
  }
  flush();
  return out;
}

bool has(const std::vector<std::string>& w, std::initializer_list<const char*> any) {
  for (const auto& x : w)
    for (const char* a : any)
      if (x == a) return true;
  return false;
}

enum class Side : std::uint8_t { None, Left, Right };
enum class Limb : std::uint8_t { None, Leg, Arm };

Side side_of(const std::vector<std::string>& w) {
  if (has(w, {"left", "l", "lft"})) return Side::Left;
  if (has(w, {"right", "r", "rt", "rgt"})) return Side::Right;
  return Side::None;
}

Limb limb_of(const std::vector<std::string>& w) {
  if (has(w, {"leg", "thigh", "upleg", "knee", "shin", "calf", "foot", "ankle", "toe", "toes", "ball"})) return Limb::Leg;
  if (has(w, {"arm", "shoulder", "clavicle", "collar", "elbow", "forearm", "hand", "wrist"})) return Limb::Arm;
  return Limb::None;
}

bool is_ancestor(const skeleton::Skeleton& s, int a, int j) {
  return a >= 0 && j > a && j < s.subtree_end(static_cast<std::size_t>(a));
}

// The deepest joint that is an ancestor of (or is) both a and b.
int common_ancestor(const skeleton::Skeleton& s, int a, int b) {
  for (int x = a; x >= 0; x = s.parents()[static_cast<std::size_t>(x)]) {
    if (x == b || is_ancestor(s, x, b)) return x;
  }
  return -1;
}

}  // namespace

const char* to_string(HumanBone b) noexcept { return kNames[static_cast<std::size_t>(b)]; }

std::optional<HumanBone> human_bone_from_string(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kHumanBoneCount; ++i) {
    if (name == kNames[i]) return static_cast<HumanBone>(i);
  }
  return std::nullopt;
}

std::optional<HumanBone> child_bone(HumanBone b) noexcept {
  switch (b) {
    case HB::Hips: return HB::Spine;
    case HB::Spine: return HB::Chest;
    case HB::Chest: return HB::UpperChest;
    case HB::UpperChest: return HB::Neck;
    case HB::Neck: return HB::Head;
    case HB::LeftShoulder: return HB::LeftUpperArm;
    case HB::LeftUpperArm: return HB::LeftLowerArm;
    case HB::LeftLowerArm: return HB::LeftHand;
    case HB::RightShoulder: return HB::RightUpperArm;
    case HB::RightUpperArm: return HB::RightLowerArm;
    case HB::RightLowerArm: return HB::RightHand;
    case HB::LeftUpperLeg: return HB::LeftLowerLeg;
    case HB::LeftLowerLeg: return HB::LeftFoot;
    case HB::LeftFoot: return HB::LeftToes;
    case HB::RightUpperLeg: return HB::RightLowerLeg;
    case HB::RightLowerLeg: return HB::RightFoot;
    case HB::RightFoot: return HB::RightToes;
    default: return std::nullopt;
  }
}

std::size_t BoneMap::mapped() const noexcept {
  return static_cast<std::size_t>(std::count_if(joint.begin(), joint.end(), [](int j) { return j >= 0; }));
}

const char* to_string(BoneMapPreset p) noexcept {
  switch (p) {
    case BoneMapPreset::Cmu: return "cmu";
    case BoneMapPreset::Mixamo: return "mixamo";
    case BoneMapPreset::Vrm: return "vrm";
  }
  return "?";
}

std::optional<BoneMapPreset> bone_map_preset_from_string(std::string_view name) noexcept {
  for (const BoneMapPreset p : {BoneMapPreset::Cmu, BoneMapPreset::Mixamo, BoneMapPreset::Vrm}) {
    if (name == to_string(p)) return p;
  }
  return std::nullopt;
}

std::span<const BoneName> preset_names(BoneMapPreset p) noexcept {
  switch (p) {
    case BoneMapPreset::Cmu: return kCmu;
    case BoneMapPreset::Mixamo: return kMixamo;
    case BoneMapPreset::Vrm: return kVrm;
  }
  return {};
}

Result<BoneMap> make_bone_map(const skeleton::Skeleton& skeleton, std::span<const BoneName> names) {
  BoneMap map;
  for (const BoneName& n : names) {
    const int j = skeleton.find(n.joint);
    if (j < 0) return fail(std::string(to_string(n.bone)) + ": no joint \"" + std::string(n.joint) + "\" in the skeleton");
    for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
      if (map.joint[b] == j && static_cast<HumanBone>(b) != n.bone) {
        return fail(std::string(to_string(n.bone)) + ": joint \"" + std::string(n.joint) + "\" already plays " + kNames[b]);
      }
    }
    map.joint[static_cast<std::size_t>(n.bone)] = j;
  }
  return map;
}

BoneMap preset_bone_map(const skeleton::Skeleton& skeleton, BoneMapPreset p) {
  BoneMap map;
  for (const BoneName& n : preset_names(p)) {
    int j = skeleton.find(n.joint);
    if (j < 0 && p == BoneMapPreset::Mixamo) j = skeleton.find(n.joint.substr(n.joint.find(':') + 1));
    if (j >= 0) map.joint[static_cast<std::size_t>(n.bone)] = j;
  }
  return map;
}

BoneMap guess_bone_map(const skeleton::Skeleton& skeleton) {
  // A preset that knows the skeleton.
  BoneMap best;
  for (const BoneMapPreset p : {BoneMapPreset::Cmu, BoneMapPreset::Mixamo, BoneMapPreset::Vrm}) {
    const BoneMap m = preset_bone_map(skeleton, p);
    const bool legs = m[HB::Hips] >= 0 && m[HB::LeftUpperLeg] >= 0 && m[HB::RightUpperLeg] >= 0 && m[HB::LeftFoot] >= 0 && m[HB::RightFoot] >= 0;
    if (legs && m.mapped() > best.mapped()) best = m;
  }
  if (best.mapped() > 0) return best;

  // By words and hierarchy. Each joint's side and limb from its name.
  const std::size_t n = skeleton.joint_count();
  const skeleton::Pose& rest = skeleton.rest_pose();
  std::vector<std::vector<std::string>> w(n);
  std::vector<Side> side(n);
  std::vector<Limb> limb(n);
  for (std::size_t j = 0; j < n; ++j) {
    w[j] = words(skeleton.names()[j]);
    side[j] = side_of(w[j]);
    limb[j] = limb_of(w[j]);
  }
  const auto zero_length = [&](std::size_t j) { return skeleton.parents()[j] >= 0 && glm::length(rest.translation[j]) < 1e-6F; };
  // A limb's joints, root to tip (depth first order is root to tip along a chain), without joints
  // at their parent's place (CMU's LHipJoint) unless named for a bone.
  const auto chain = [&](Side s, Limb l) {
    std::vector<int> c;
    for (std::size_t j = 0; j < n; ++j) {
      if (side[j] == s && limb[j] == l && !(zero_length(j) && has(w[j], {"joint"}))) c.push_back(static_cast<int>(j));
    }
    return c;
  };
  BoneMap map;
  const auto set = [&](HumanBone b, int j) {
    if (j >= 0) map.joint[static_cast<std::size_t>(b)] = j;
  };
  // Limbs: by a keyword where the names have one, else by order along the limb.
  const auto assign = [&](const std::vector<int>& c, std::initializer_list<std::pair<HumanBone, std::initializer_list<const char*>>> bones) {
    std::vector<char> used(c.size(), 0);
    std::vector<HumanBone> unassigned;
    for (const auto& [bone, keys] : bones) {
      int found = -1;
      for (std::size_t k = 0; k < c.size() && found < 0; ++k) {
        if (!used[k] && has(w[static_cast<std::size_t>(c[k])], keys)) found = static_cast<int>(k);
      }
      if (found >= 0) {
        used[static_cast<std::size_t>(found)] = 1;
        set(bone, c[static_cast<std::size_t>(found)]);
      } else {
        unassigned.push_back(bone);
      }
    }
    // The rest in order: the remaining joints, root to tip, to the remaining bones, root to tip.
    std::size_t k = 0;
    for (const HumanBone bone : unassigned) {
      while (k < c.size() && used[k]) ++k;
      if (k >= c.size()) break;
      // Only in the order of the limb: not before a bone already found further in.
      set(bone, c[k]);
      used[k] = 1;
    }
  };
  for (const Side s : {Side::Left, Side::Right}) {
    const bool left = s == Side::Left;
    const std::vector<int> leg = chain(s, Limb::Leg), arm = chain(s, Limb::Arm);
    assign(leg, {{left ? HB::LeftUpperLeg : HB::RightUpperLeg, {"thigh", "upleg", "upper", "up", "hip"}},
                 {left ? HB::LeftLowerLeg : HB::RightLowerLeg, {"knee", "shin", "calf", "lower"}},
                 {left ? HB::LeftFoot : HB::RightFoot, {"foot", "ankle"}},
                 {left ? HB::LeftToes : HB::RightToes, {"toe", "toes", "ball"}}});
    const bool has_shoulder = std::any_of(arm.begin(), arm.end(), [&](int j) { return has(w[static_cast<std::size_t>(j)], {"shoulder", "clavicle", "collar"}); });
    if (!has_shoulder) {
      assign(arm, {{left ? HB::LeftUpperArm : HB::RightUpperArm, {"upperarm", "upper", "up"}},
                          {left ? HB::LeftLowerArm : HB::RightLowerArm, {"forearm", "fore", "elbow", "lower"}},
                          {left ? HB::LeftHand : HB::RightHand, {"hand", "wrist"}}});
    } else {
      assign(arm, {{left ? HB::LeftShoulder : HB::RightShoulder, {"shoulder", "clavicle", "collar"}},
                          {left ? HB::LeftUpperArm : HB::RightUpperArm, {"upperarm", "upper", "up"}},
                          {left ? HB::LeftLowerArm : HB::RightLowerArm, {"forearm", "fore", "elbow", "lower"}},
                          {left ? HB::LeftHand : HB::RightHand, {"hand", "wrist"}}});
    }
  }
  // The hips: where the legs meet. The spine: from there to where the arms meet.
  const int hips = map[HB::LeftUpperLeg] >= 0 && map[HB::RightUpperLeg] >= 0 ? common_ancestor(skeleton, map[HB::LeftUpperLeg], map[HB::RightUpperLeg]) : -1;
  set(HB::Hips, hips);
  const int left_arm = map[HB::LeftShoulder] >= 0 ? map[HB::LeftShoulder] : map[HB::LeftUpperArm];
  const int right_arm = map[HB::RightShoulder] >= 0 ? map[HB::RightShoulder] : map[HB::RightUpperArm];
  const int chest = left_arm >= 0 && right_arm >= 0 ? common_ancestor(skeleton, left_arm, right_arm) : -1;
  if (hips >= 0 && chest > hips && is_ancestor(skeleton, hips, chest)) {
    std::vector<int> spine;  // hips (exclusive) to chest (inclusive), root first
    for (int x = chest; x != hips; x = skeleton.parents()[static_cast<std::size_t>(x)]) spine.insert(spine.begin(), x);
    if (spine.size() == 1) {
      set(HB::Spine, spine[0]);
    } else if (spine.size() == 2) {
      set(HB::Spine, spine[0]);
      set(HB::Chest, spine[1]);
    } else {
      set(HB::Spine, spine[0]);
      set(HB::Chest, spine[1]);
      set(HB::UpperChest, spine.back());
    }
    // Neck and head: the chest's child chain without a side.
    std::vector<int> neck;
    for (int j = chest + 1; j < skeleton.subtree_end(static_cast<std::size_t>(chest)); ++j) {
      if (side[static_cast<std::size_t>(j)] == Side::None && limb[static_cast<std::size_t>(j)] == Limb::None) neck.push_back(j);
    }
    const auto head = std::find_if(neck.begin(), neck.end(), [&](int j) { return has(w[static_cast<std::size_t>(j)], {"head"}); });
    if (!neck.empty()) {
      set(HB::Neck, neck[0]);
      if (head != neck.end() && *head != neck[0]) {
        set(HB::Head, *head);
      } else if (neck.size() > 1) {
        set(HB::Head, neck[1]);
      }
    }
  }
  return map;
}

Result<BoneMap> bone_map_from_json_text(std::string_view text, const skeleton::Skeleton& skeleton) {
  using namespace json_fields;  // NOLINT(google-build-using-namespace): the readers' vocabulary
  auto parsed = parse(text);
  if (!parsed) return tl::unexpected(parsed.error());
  const json& j = *parsed;
  if (!j.is_object()) return wrong("(the file)", "an object", j);
  KINEMA_TRY(known(j, "", {"format", "version", "name", "description", "bones"}));
  if (!j.contains("format") || j["format"] != "kinema-bone-map") return wrong("format", "\"kinema-bone-map\"", j.value("format", json()));
  if (!j.contains("version") || j["version"] != 1) return wrong("version", "1", j.value("version", json()));
  if (!j.contains("bones") || !j["bones"].is_object()) return wrong("bones", "an object from bone names to joint names", j.value("bones", json()));
  std::vector<BoneName> names;
  std::vector<std::string> joints;  // (the views in `names` point into these)
  joints.reserve(j["bones"].size());
  for (auto it = j["bones"].begin(); it != j["bones"].end(); ++it) {
    const std::string path = "bones." + it.key();
    const auto bone = human_bone_from_string(it.key());
    if (!bone) {
      std::string all;
      for (const char* b : kNames) all += (all.empty() ? "" : ", ") + std::string(b);
      return fail(path + ": not a bone (expected one of " + all + ")");
    }
    if (!it.value().is_string()) return wrong(path, "a joint name", it.value());
    joints.push_back(it.value().get<std::string>());
    names.push_back({*bone, joints.back()});
  }
  auto map = make_bone_map(skeleton, names);
  if (!map) return tl::unexpected(map.error().within("bones"));
  return map;
}

Result<BoneMap> read_bone_map_file(const std::string& path, const skeleton::Skeleton& skeleton) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  auto map = bone_map_from_json_text(*bytes, skeleton);
  if (!map) return tl::unexpected(map.error().within(path));
  return map;
}

std::string bone_map_to_json_text(const BoneMap& map, const skeleton::Skeleton& skeleton) {
  nlohmann::ordered_json bones = nlohmann::ordered_json::object();
  for (std::size_t b = 0; b < kHumanBoneCount; ++b) {
    if (map.joint[b] >= 0) bones[kNames[b]] = skeleton.names()[static_cast<std::size_t>(map.joint[b])];
  }
  nlohmann::ordered_json j = {{"format", "kinema-bone-map"}, {"version", 1}, {"bones", bones}};
  return j.dump(2) + "\n";
}

}  // namespace kinema::mocap
