// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Which joint of a skeleton is which bone of a human: the vocabulary retargeting speaks. The bones
// are VRM 1.0's humanoid bones (the names VRM, three-vrm and Unity's Mecanim share), without the
// fingers and eyes; a bone map gives, for one skeleton, the joint that plays each bone (not every
// bone need be there). Maps come from presets (CMU's BVH names, Mixamo's, VRM's own), from a guess
// by name and hierarchy, or from a JSON file a person edits:
//   {"format": "kinema-bone-map", "version": 1, "bones": {"hips": "torso_joint_1", "leftUpperLeg": "leg_joint_L_1", ...}}
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "kinema/core/result.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::mocap {

enum class HumanBone : std::uint8_t {
  Hips, Spine, Chest, UpperChest, Neck, Head,
  LeftShoulder, LeftUpperArm, LeftLowerArm, LeftHand,
  RightShoulder, RightUpperArm, RightLowerArm, RightHand,
  LeftUpperLeg, LeftLowerLeg, LeftFoot, LeftToes,
  RightUpperLeg, RightLowerLeg, RightFoot, RightToes,
};
inline constexpr std::size_t kHumanBoneCount = 22;

/// VRM's name: "hips", "leftUpperArm", ...
const char* to_string(HumanBone b) noexcept;
std::optional<HumanBone> human_bone_from_string(std::string_view name) noexcept;

/// The next bone out along the bone's limb or the spine (what its direction points at): upper leg to
/// lower leg, spine to chest, hand and toes and head to none.
std::optional<HumanBone> child_bone(HumanBone b) noexcept;

/// The bones' joints in one skeleton: -1 where the skeleton has no such bone.
struct BoneMap {
  std::array<int, kHumanBoneCount> joint;
  BoneMap() { joint.fill(-1); }
  [[nodiscard]] int operator[](HumanBone b) const noexcept { return joint[static_cast<std::size_t>(b)]; }
  [[nodiscard]] std::size_t mapped() const noexcept;
};

/// A bone and a joint name, as presets and files give them.
struct BoneName {
  HumanBone bone;
  std::string_view joint;
};

enum class BoneMapPreset : std::uint8_t {
  Cmu,     ///< The CMU database's BVH files (Hips, LeftUpLeg, LeftLeg, LeftFoot, LowerBack, Spine1, ...).
  Mixamo,  ///< Mixamo's rigs (mixamorig:Hips, mixamorig:LeftUpLeg, ...; the prefix optional).
  Vrm,     ///< Joints named as the bones themselves (hips, leftUpperLeg, ...).
};
const char* to_string(BoneMapPreset p) noexcept;
std::optional<BoneMapPreset> bone_map_preset_from_string(std::string_view name) noexcept;
std::span<const BoneName> preset_names(BoneMapPreset p) noexcept;

/// A map from bone and joint names; every named joint must exist ("leftFoot: no joint \"foot_L\" in
/// the skeleton"); a joint may play one bone only.
Result<BoneMap> make_bone_map(const skeleton::Skeleton& skeleton, std::span<const BoneName> names);

/// A preset applied to a skeleton: the bones whose joints it has (for Mixamo with or without the
/// "mixamorig:" prefix).
BoneMap preset_bone_map(const skeleton::Skeleton& skeleton, BoneMapPreset p);

/// A guess: the preset that maps most bones when one maps at least the hips and both legs, else
/// joints matched by their names' words (left/right/l/r, hip/pelvis, spine, chest, neck, head,
/// shoulder/clavicle, arm, forearm/elbow, hand/wrist, thigh/upleg, leg/knee/shin, foot/ankle, toe),
/// limbs by side and then by order along the limb (leg_joint_L_1, _2, _3, _5 become upper leg, lower
/// leg, foot and toes). Check the result: a guess can be wrong.
BoneMap guess_bone_map(const skeleton::Skeleton& skeleton);

/// A kinema-bone-map JSON text applied to a skeleton (errors name the field: "bones.leftFoot: no
/// joint \"foot_L\" in the skeleton", "bones.leftFot: not a bone (expected hips, spine, ...)").
Result<BoneMap> bone_map_from_json_text(std::string_view text, const skeleton::Skeleton& skeleton);
/// The same from a file; errors start with the path.
Result<BoneMap> read_bone_map_file(const std::string& path, const skeleton::Skeleton& skeleton);
/// A map as a kinema-bone-map JSON text (for the studio's editor and `kinema retarget --save-map`).
std::string bone_map_to_json_text(const BoneMap& map, const skeleton::Skeleton& skeleton);

}  // namespace kinema::mocap
