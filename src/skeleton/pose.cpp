// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/pose.h"

#include <cmath>

#include "core/simd4.h"
#include "kinema/core/assert.h"

namespace kinema::skeleton {
namespace {

// The rotation-scale columns and translation of T * R * S, written straight into an affine matrix
// (glm's mat4_cast then three products would do 3x the work).
inline void compose(const glm::vec3& t, const glm::quat& q, const glm::vec3& s, glm::mat4& m) noexcept {
  const float x2 = q.x + q.x, y2 = q.y + q.y, z2 = q.z + q.z;
  const float xx = q.x * x2, yy = q.y * y2, zz = q.z * z2;
  const float xy = q.x * y2, xz = q.x * z2, yz = q.y * z2;
  const float wx = q.w * x2, wy = q.w * y2, wz = q.w * z2;
  m[0] = glm::vec4((1.0F - (yy + zz)) * s.x, (xy + wz) * s.x, (xz - wy) * s.x, 0.0F);
  m[1] = glm::vec4((xy - wz) * s.y, (1.0F - (xx + zz)) * s.y, (yz + wx) * s.y, 0.0F);
  m[2] = glm::vec4((xz + wy) * s.z, (yz - wx) * s.z, (1.0F - (xx + yy)) * s.z, 0.0F);
  m[3] = glm::vec4(t, 1.0F);
}

// parent * local for affine matrices (bottom rows 0 0 0 1): 36 multiply-adds instead of 64, a column
// at a time in four lanes (core/simd4.h), each lane ((p0 x + p1 y) + p2 z) (+ p3): the same bits in
// every build.
using namespace simd;  // NOLINT(google-build-using-namespace): F4 and its four operations

inline void affine_product(const glm::mat4& p, const glm::mat4& l, glm::mat4& r) noexcept {
  const F4 p0 = load4(&p[0][0]), p1 = load4(&p[1][0]), p2 = load4(&p[2][0]);
  for (int c = 0; c < 3; ++c) {
    store4(&r[c][0], add4(add4(mul4(p0, splat4(l[c].x)), mul4(p1, splat4(l[c].y))), mul4(p2, splat4(l[c].z))));
  }
  store4(&r[3][0], add4(add4(add4(mul4(p0, splat4(l[3].x)), mul4(p1, splat4(l[3].y))), mul4(p2, splat4(l[3].z))), load4(&p[3][0])));
}


}  // namespace

glm::mat4 to_matrix(const JointTransform& t) noexcept {
  glm::mat4 m;
  compose(t.translation, t.rotation, t.scale, m);
  return m;
}

JointTransform decompose(const glm::mat4& m) noexcept {
  JointTransform t;
  t.translation = glm::vec3(m[3]);
  glm::vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  t.scale = glm::vec3(glm::length(c0), glm::length(c1), glm::length(c2));
  if (glm::dot(glm::cross(c0, c1), c2) < 0.0F) t.scale.x = -t.scale.x;
  const glm::mat3 r(t.scale.x != 0.0F ? c0 / t.scale.x : glm::vec3(1, 0, 0), t.scale.y != 0.0F ? c1 / t.scale.y : glm::vec3(0, 1, 0),
                    t.scale.z != 0.0F ? c2 / t.scale.z : glm::vec3(0, 0, 1));
  t.rotation = glm::normalize(glm::quat_cast(r));
  return t;
}

void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<glm::mat4> model, const glm::mat4& root) noexcept {
  local_to_model(skeleton, pose, 0, model, root);
}

void local_to_model(const Skeleton& skeleton, const Pose& pose, int from, std::span<glm::mat4> model, const glm::mat4& root) noexcept {
  const std::size_t n = skeleton.joint_count();
  KINEMA_ASSERT(model.size() >= n && pose.size() >= n, "local_to_model: model and pose need joint_count() entries");
  if (n == 0) return;
  KINEMA_ASSERT(from >= 0 && static_cast<std::size_t>(from) < n, "local_to_model: joint out of range");
  const int* parents = skeleton.parents().data();
  const std::size_t end = from == 0 ? n : static_cast<std::size_t>(skeleton.subtree_end(static_cast<std::size_t>(from)));
  glm::mat4 local;
  for (std::size_t i = static_cast<std::size_t>(from); i < end; ++i) {
    compose(pose.translation[i], pose.rotation[i], pose.scale[i], local);
    const int p = parents[i];
    affine_product(p < 0 ? root : model[static_cast<std::size_t>(p)], local, model[i]);
  }
}

void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<const int> from, std::span<glm::mat4> model,
                    const glm::mat4& root) noexcept {
  int covered_end = -1;
  for (const int j : from) {
    if (j < covered_end) continue;
    local_to_model(skeleton, pose, j, model, root);
    covered_end = skeleton.subtree_end(static_cast<std::size_t>(j));
  }
}

void model_to_local(const Skeleton& skeleton, std::span<const glm::mat4> model, Pose& pose, const glm::mat4& root) noexcept {
  const std::size_t n = skeleton.joint_count();
  KINEMA_ASSERT(model.size() >= n, "model_to_local: model needs joint_count() matrices");
  pose.resize(n);
  const glm::mat4 root_inverse = glm::inverse(root);
  for (std::size_t i = 0; i < n; ++i) {
    const int p = skeleton.parents()[i];
    const glm::mat4 parent_inverse = p < 0 ? root_inverse : glm::inverse(model[static_cast<std::size_t>(p)]);
    pose.set(i, decompose(parent_inverse * model[i]));
  }
}

void blend(const Skeleton& skeleton, std::span<const BlendLayer> layers, Pose& out) {
  const std::size_t n = skeleton.joint_count();
  out.resize(n);
  const Pose& rest = skeleton.rest_pose();
  for (std::size_t i = 0; i < n; ++i) {
    glm::vec3 t(0.0F), s(0.0F);
    glm::quat q(0.0F, 0.0F, 0.0F, 0.0F);
    float total = 0.0F;
    bool first = true;
    glm::quat reference = rest.rotation[i];
    for (const BlendLayer& layer : layers) {
      KINEMA_ASSERT(layer.pose != nullptr && layer.pose->size() >= n, "blend: a layer's pose is missing or too small");
      float w = layer.weight;
      if (!layer.joint_weights.empty()) w *= layer.joint_weights[i];
      if (!(w > 0.0F)) continue;
      const glm::quat& r = layer.pose->rotation[i];
      if (first) {
        reference = r;
        first = false;
      }
      const float sign = glm::dot(r, reference) < 0.0F ? -1.0F : 1.0F;
      t += w * layer.pose->translation[i];
      s += w * layer.pose->scale[i];
      q = q + (sign * w) * r;
      total += w;
    }
    if (total < 1.0F) {
      const float w = 1.0F - total;
      const float sign = glm::dot(rest.rotation[i], reference) < 0.0F ? -1.0F : 1.0F;
      t += w * rest.translation[i];
      s += w * rest.scale[i];
      q = q + (sign * w) * rest.rotation[i];
      total = 1.0F;
    }
    out.translation[i] = t / total;
    out.scale[i] = s / total;
    out.rotation[i] = glm::normalize(q);
  }
}

}  // namespace kinema::skeleton
