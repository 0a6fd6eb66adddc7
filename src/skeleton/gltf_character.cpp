// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/gltf_character.h"

#include <algorithm>

namespace kinema::skeleton {

Result<Character> character_from_gltf(const anim::GltfAnimations& file, const std::string& source) {
  Character c;
  const std::size_t nodes = file.nodes.size();
  // The skeleton: every skin's joints and all their ancestors, so that model space is world space
  // (three.js's Bone.matrixWorld; glTF: the skinned mesh node's own transform is not used).
  std::vector<char> in_skeleton(nodes, 0);
  for (const anim::GltfSkin& skin : file.skins) {
    for (int j : skin.joints) {
      for (int k = j; k >= 0 && !in_skeleton[static_cast<std::size_t>(k)]; k = file.nodes[static_cast<std::size_t>(k)].parent) {
        in_skeleton[static_cast<std::size_t>(k)] = 1;
      }
    }
  }
  RawSkeleton raw;
  std::vector<int> raw_of_node(nodes, -1);
  for (std::size_t n = 0; n < nodes; ++n) {
    if (in_skeleton[n]) {
      raw_of_node[n] = static_cast<int>(raw.joints.size());
      raw.joints.emplace_back();
    }
  }
  for (std::size_t n = 0; n < nodes; ++n) {
    if (!in_skeleton[n]) continue;
    const anim::GltfNode& node = file.nodes[n];
    RawJoint& j = raw.joints[static_cast<std::size_t>(raw_of_node[n])];
    j.name = node.name;
    j.node_index = static_cast<int>(n);
    j.parent = node.parent < 0 ? -1 : raw_of_node[static_cast<std::size_t>(node.parent)];
    j.rest.translation = glm::vec3(node.translation);
    j.rest.rotation = glm::quat(node.rotation);
    j.rest.scale = glm::vec3(node.scale);
  }
  // Unnamed nodes keep "" (as three.js does); two nodes with the same name get the second renamed,
  // since joints bind to clips by node index first.
  for (std::size_t i = 0; i < raw.joints.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (!raw.joints[i].name.empty() && raw.joints[i].name == raw.joints[k].name) {
        c.warnings.push_back("node " + std::to_string(raw.joints[i].node_index) + ": the name \"" + raw.joints[i].name +
                             "\" is taken, renamed \"" + raw.joints[i].name + " (node " + std::to_string(raw.joints[i].node_index) + ")\"");
        raw.joints[i].name += " (node " + std::to_string(raw.joints[i].node_index) + ")";
        break;
      }
    }
  }
  auto skeleton = Skeleton::build(raw);
  if (!skeleton) return tl::unexpected(skeleton.error().within(source + ": nodes"));
  c.skeleton = std::move(*skeleton);

  // Each skin's inverse bind matrices, float as the skins use them, checked once for all its meshes.
  std::vector<std::vector<glm::mat4>> inverse_binds(file.skins.size());
  for (std::size_t s = 0; s < file.skins.size(); ++s) {
    const anim::GltfSkin& skin = file.skins[s];
    CharacterSkin cs;
    cs.name = skin.name;
    for (int j : skin.joints) cs.joints.push_back(c.skeleton.find_node(j));
    cs.root = skin.skeleton < 0 ? -1 : c.skeleton.find_node(skin.skeleton);
    c.skins.push_back(std::move(cs));
    inverse_binds[s].assign(skin.inverse_bind.begin(), skin.inverse_bind.end());
    if (auto ok = validate_inverse_bind(inverse_binds[s]); !ok) {
      return tl::unexpected(ok.error().within(source + ": skins[" + std::to_string(s) + "].inverseBindMatrices (accessor " +
                                              std::to_string(skin.inverse_bind_accessor) + ")"));
    }
  }
  for (const anim::GltfSkinnedPrimitive& prim : file.skinned_primitives) {
    const std::string at = source + ": meshes[" + std::to_string(prim.mesh) + "].primitives[" + std::to_string(prim.primitive) + "]";
    if (prim.joint_sets.empty()) return fail(at + ".attributes: a skinned primitive needs JOINTS_0 and WEIGHTS_0");
    RawSkin rs;
    rs.joints = c.skins[static_cast<std::size_t>(prim.skin)].joints;
    rs.inverse_bind = inverse_binds[static_cast<std::size_t>(prim.skin)];
    const std::size_t vertices = prim.positions.size() / 3;
    rs.positions.resize(vertices);
    for (std::size_t v = 0; v < vertices; ++v) rs.positions[v] = glm::vec3(prim.positions[3 * v], prim.positions[3 * v + 1], prim.positions[3 * v + 2]);
    if (!prim.normals.empty()) {
      rs.normals.resize(vertices);
      for (std::size_t v = 0; v < vertices; ++v) rs.normals[v] = glm::vec3(prim.normals[3 * v], prim.normals[3 * v + 1], prim.normals[3 * v + 2]);
    }
    const std::size_t sets = prim.joint_sets.size();
    rs.influences = static_cast<int>(4 * sets);
    rs.vertex_joints.resize(vertices * 4 * sets);
    rs.vertex_weights.resize(vertices * 4 * sets);
    for (std::size_t k = 0; k < sets; ++k) {
      for (std::size_t v = 0; v < vertices; ++v) {
        for (std::size_t i = 0; i < 4; ++i) {
          rs.vertex_joints[v * 4 * sets + 4 * k + i] = prim.joint_sets[k][4 * v + i];
          rs.vertex_weights[v * 4 * sets + 4 * k + i] = prim.weight_sets[k][4 * v + i];
        }
      }
      rs.influence_sources.push_back("attributes.JOINTS_" + std::to_string(k) + "/WEIGHTS_" + std::to_string(k) + " (accessors " +
                                     std::to_string(prim.joints_accessors[k]) + ", " + std::to_string(prim.weights_accessors[k]) + ")");
    }
    auto built = Skin::build(rs, c.skeleton.joint_count());
    if (!built) return tl::unexpected(built.error().within(at));
    CharacterMesh mesh;
    mesh.name = prim.name;
    mesh.node = prim.node;
    mesh.gltf_skin = prim.skin;
    mesh.skin = std::move(*built);
    mesh.indices = prim.indices;
    c.meshes.push_back(std::move(mesh));
  }
  for (std::size_t i = 0; i < file.clips.size(); ++i) {
    auto clip = anim::Clip::build(file.clips[i]);
    if (!clip) return tl::unexpected(clip.error().within(source + ": animations[" + std::to_string(i) + "]"));
    c.clips.push_back(std::move(*clip));
  }
  c.warnings.insert(c.warnings.end(), file.warnings.begin(), file.warnings.end());
  return c;
}

Result<Character> read_gltf_character(const std::string& path) {
  auto file = anim::read_gltf(path);
  if (!file) return tl::unexpected(file.error());
  return character_from_gltf(*file, path);
}

}  // namespace kinema::skeleton
