// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A glTF file as a character: its skins' joints (and their ancestors, so that model space is the
// file's world space) as one Skeleton, every animation as a clip bound to it, and every skinned mesh
// primitive as a Skin. Read through the anim module's tinygltf reader.
#include <string>
#include <vector>

#include "kinema/anim/clip.h"
#include "kinema/anim/gltf.h"
#include "kinema/core/result.h"
#include "kinema/skeleton/skeleton.h"
#include "kinema/skeleton/skin.h"

namespace kinema::skeleton {

/// A skinned mesh primitive of the file.
struct CharacterMesh {
  std::string name;       ///< The glTF mesh's name.
  int node = 0;           ///< The glTF node that draws it.
  int gltf_skin = 0;      ///< Index of its skin in the file.
  Skin skin;              ///< Joints mapped to the character's skeleton.
  std::vector<std::uint32_t> indices;  ///< Triangle vertex indices (empty: the vertices in order).
};

/// One skin of the file: its joints in the file's order, as skeleton joints.
struct CharacterSkin {
  std::string name;
  std::vector<int> joints;  ///< Skeleton joint per skin joint.
  int root = -1;            ///< The skin's "skeleton" root as a skeleton joint, -1 when the file names none.
};

struct Character {
  Skeleton skeleton;                 ///< Every skin's joints and their ancestors, in world space.
  std::vector<anim::Clip> clips;     ///< One per glTF animation (targets carry node indices).
  std::vector<CharacterSkin> skins;
  std::vector<CharacterMesh> meshes;
  std::vector<std::string> warnings;
};

/// Reads a .gltf or .glb file. Errors name the file and the accessor or JSON path at fault
/// ("CesiumMan.gltf: meshes[0].primitives[0]: attributes.JOINTS_0/WEIGHTS_0 (accessors 1, 5): vertex 12
/// influence 0: weight -0.25 is negative", "...: skins[0].inverseBindMatrices (accessor 9): inverse bind
/// matrix 0: not invertible (determinant 0)").
Result<Character> read_gltf_character(const std::string& path);

/// The same from a file already read (`source` names it in errors).
Result<Character> character_from_gltf(const anim::GltfAnimations& file, const std::string& source);

}  // namespace kinema::skeleton
