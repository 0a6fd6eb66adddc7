// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// What the bindings share to hand arrays across the boundary: a file's bytes in (one copy into wasm
// memory), and views out over the engine's own memory (a Float32Array, valid until wasm memory grows:
// use it at once), including a skeleton's joint positions and a character's skinning matrices.
#include <emscripten/val.h>

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/skeleton/gltf_character.h"
#include "kinema/skeleton/skin.h"

namespace kinema::web {

/// A Uint8Array's (or array's) bytes.
inline std::vector<std::uint8_t> bytes_of(const emscripten::val& array) { return emscripten::convertJSArrayToNumberVector<std::uint8_t>(array); }

/// n floats at data as a Float32Array view.
inline emscripten::val float_view(const float* data, std::size_t n) { return emscripten::val(emscripten::typed_memory_view(n, data)); }

/// The joints' positions from their model matrices, x, y, z per joint, into `scratch`, as a view.
inline emscripten::val joint_positions_view(std::span<const glm::mat4> model, std::vector<float>& scratch) {
  scratch.resize(3 * model.size());
  for (std::size_t j = 0; j < model.size(); ++j) {
    for (int k = 0; k < 3; ++k) scratch[3 * j + static_cast<std::size_t>(k)] = model[j][3][k];
  }
  return float_view(scratch.data(), scratch.size());
}

/// glTF skin `gltf_skin`'s skinning matrices for the pose's model matrices, 16 floats per joint of
/// the skin in its order (what three.js's Skeleton.boneMatrices holds), into `scratch`; null for a
/// skin no mesh of the character uses.
inline emscripten::val skin_matrices_view(const skeleton::Character& character, int gltf_skin, std::span<const glm::mat4> model,
                                          std::vector<glm::mat4>& scratch) {
  for (const skeleton::CharacterMesh& mesh : character.meshes) {
    if (mesh.gltf_skin != gltf_skin || mesh.skin.joint_count() == 0) continue;
    scratch.resize(mesh.skin.joint_count());
    skeleton::skinning_matrices(mesh.skin, model, scratch);
    return float_view(&scratch[0][0][0], 16 * scratch.size());
  }
  return emscripten::val::null();
}

}  // namespace kinema::web
