// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/stick_figure.h"

#include <cmath>

#include "kinema/skeleton/pose.h"

namespace kinema::mocap {
namespace {

// Eight flat triangles from `from` to `to`, widest a sixth of the way along, bound to `joint`.
void add_bone(const glm::vec3& from, const glm::vec3& to, std::uint32_t joint, anim::GltfSkinnedPrimitive& mesh) {
  const glm::vec3 d = to - from;
  const float length = glm::length(d);
  if (!(length > 0.0F)) return;
  const glm::vec3 axis = d / length;
  const glm::vec3 helper = std::abs(axis.y) < 0.9F ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 u = glm::normalize(glm::cross(axis, helper)) * (0.1F * length);
  const glm::vec3 v = glm::cross(axis, u);
  const glm::vec3 base = from + d * (1.0F / 6.0F);
  const glm::vec3 ring[4] = {base + u, base + v, base - u, base - v};
  const auto triangle = [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (const glm::vec3& p : {a, b, c}) {
      const auto index = static_cast<std::uint32_t>(mesh.positions.size() / 3);
      mesh.positions.insert(mesh.positions.end(), {p.x, p.y, p.z});
      mesh.normals.insert(mesh.normals.end(), {n.x, n.y, n.z});
      mesh.indices.push_back(index);
      mesh.joint_sets[0].insert(mesh.joint_sets[0].end(), {joint, 0, 0, 0});
      mesh.weight_sets[0].insert(mesh.weight_sets[0].end(), {1.0F, 0.0F, 0.0F, 0.0F});
    }
  };
  for (int k = 0; k < 4; ++k) {
    triangle(from, ring[(k + 1) % 4], ring[k]);
    triangle(to, ring[k], ring[(k + 1) % 4]);
  }
}

}  // namespace

anim::GltfAnimations stick_figure_gltf(const skeleton::Skeleton& skeleton, const anim::RawClip& clip) {
  anim::GltfAnimations file;
  const std::size_t n = skeleton.joint_count();
  const skeleton::Pose& rest = skeleton.rest_pose();
  std::vector<glm::mat4> model(n);
  skeleton::local_to_model(skeleton, rest, model);
  anim::GltfSkin skin;
  skin.name = "skeleton";
  for (std::size_t j = 0; j < n; ++j) {
    anim::GltfNode node;
    node.index = static_cast<int>(j);
    node.name = skeleton.names()[j];
    node.parent = skeleton.parents()[j];
    node.translation = Vec3(rest.translation[j]);
    node.rotation = Quat(rest.rotation[j].w, rest.rotation[j].x, rest.rotation[j].y, rest.rotation[j].z);
    node.scale = Vec3(rest.scale[j]);
    file.nodes.push_back(std::move(node));
    skin.joints.push_back(static_cast<int>(j));
    skin.inverse_bind.push_back(glm::inverse(Mat4(model[j])));
  }
  skin.skeleton = n > 0 ? 0 : -1;
  anim::GltfNode figure;
  figure.index = static_cast<int>(n);
  figure.name = "stick figure";
  file.nodes.push_back(figure);
  file.skins.push_back(std::move(skin));
  anim::GltfSkinnedPrimitive mesh;
  mesh.node = static_cast<int>(n);
  mesh.name = "stick figure";
  mesh.joint_sets.resize(1);
  mesh.weight_sets.resize(1);
  for (std::size_t j = 0; j < n; ++j) {
    const int parent = skeleton.parents()[j];
    if (parent < 0) continue;
    add_bone(glm::vec3(model[static_cast<std::size_t>(parent)][3]), glm::vec3(model[j][3]), static_cast<std::uint32_t>(parent), mesh);
  }
  if (!mesh.positions.empty()) file.skinned_primitives.push_back(std::move(mesh));
  file.clips.push_back(clip);
  return file;
}

}  // namespace kinema::mocap
