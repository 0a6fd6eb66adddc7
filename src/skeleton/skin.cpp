// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/skin.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/simd4.h"
#include "kinema/core/assert.h"
#include "kinema/core/format.h"
#include "kinema/core/math.h"

#include <glm/gtc/quaternion.hpp>

namespace kinema::skeleton {
namespace {


std::string influence_at(const RawSkin& raw, std::size_t v, int k) {
  std::string s = "vertex " + std::to_string(v) + " influence " + std::to_string(k);
  const auto set = static_cast<std::size_t>(k / 4);
  if (set < raw.influence_sources.size()) s = raw.influence_sources[set] + ": " + s;
  return s;
}

}  // namespace

Status validate_inverse_bind(std::span<const glm::mat4> inverse_bind) {
  for (std::size_t j = 0; j < inverse_bind.size(); ++j) {
    const glm::mat4& m = inverse_bind[j];
    bool ok = true;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ok &= std::isfinite(m[c][r]);
    if (!ok) return fail("inverse bind matrix " + std::to_string(j) + ": not finite");
    // Invertible with room to spare: the 3x3 part's determinant against the size of its columns.
    const glm::mat3 a(m);
    const float scale = glm::length(a[0]) * glm::length(a[1]) * glm::length(a[2]);
    const float det = glm::determinant(a);
    if (!(scale > 0.0F) || std::abs(det) <= 1e-6F * scale) {
      return fail("inverse bind matrix " + std::to_string(j) + ": not invertible (determinant " + to_text(det) + ")");
    }
  }
  return {};
}

Result<Skin> Skin::build(const RawSkin& raw, std::size_t skeleton_joints) {
  const std::size_t joints = raw.joints.size();
  if (joints == 0) return fail("joints: a skin needs at least one joint");
  if (joints > 65535) return fail("joints: " + std::to_string(joints) + " joints, at most 65535");
  if (raw.inverse_bind.size() != joints) {
    return fail("inverse bind matrices: " + std::to_string(raw.inverse_bind.size()) + " for " + std::to_string(joints) + " joints");
  }
  for (std::size_t j = 0; j < joints; ++j) {
    if (raw.joints[j] < 0 || static_cast<std::size_t>(raw.joints[j]) >= skeleton_joints) {
      return fail("joints[" + std::to_string(j) + "]: skeleton joint " + std::to_string(raw.joints[j]) + " is out of range (the skeleton has " +
                  std::to_string(skeleton_joints) + ")");
    }
  }
  if (auto ok = validate_inverse_bind(raw.inverse_bind); !ok) return tl::unexpected(ok.error());
  const std::size_t n = raw.positions.size();
  if (raw.influences < 1) return fail("influences: expected at least 1 per vertex, found " + std::to_string(raw.influences));
  const auto per = static_cast<std::size_t>(raw.influences);
  if (raw.vertex_joints.size() != n * per || raw.vertex_weights.size() != n * per) {
    return fail("influences: expected " + std::to_string(n * per) + " joint indices and weights (" + std::to_string(n) + " vertices x " +
                std::to_string(per) + "), found " + std::to_string(raw.vertex_joints.size()) + " and " + std::to_string(raw.vertex_weights.size()));
  }
  if (!raw.normals.empty() && raw.normals.size() != n) {
    return fail("normals: " + std::to_string(raw.normals.size()) + " for " + std::to_string(n) + " vertices");
  }
  Skin s;
  s.joints_ = raw.joints;
  s.inverse_bind_ = raw.inverse_bind;
  s.positions_ = raw.positions;
  s.normals_ = raw.normals;
  for (std::size_t v = 0; v < n; ++v) {
    if (!finite(raw.positions[v])) return fail("positions: vertex " + std::to_string(v) + " is not finite");
    if (!raw.normals.empty() && !finite(raw.normals[v])) return fail("normals: vertex " + std::to_string(v) + " is not finite");
  }
  s.influences_ = raw.influences <= 4 ? 4 : (raw.influences <= 8 ? 8 : raw.influences);
  const auto out_per = static_cast<std::size_t>(s.influences_);
  s.vertex_joints_.assign(n * out_per, 0);
  s.vertex_weights_.assign(n * out_per, 0.0F);
  std::vector<std::size_t> order(per);
  for (std::size_t v = 0; v < n; ++v) {
    double sum = 0.0;
    for (std::size_t k = 0; k < per; ++k) {
      const float w = raw.vertex_weights[v * per + k];
      const std::uint32_t j = raw.vertex_joints[v * per + k];
      if (!std::isfinite(w)) return fail(influence_at(raw, v, static_cast<int>(k)) + ": weight is not finite");
      if (w < 0.0F) return fail(influence_at(raw, v, static_cast<int>(k)) + ": weight " + to_text(w) + " is negative");
      if (w > 0.0F && j >= joints) {
        return fail(influence_at(raw, v, static_cast<int>(k)) + ": joint " + std::to_string(j) + " is past the skin's " +
                    std::to_string(joints) + " joints");
      }
      sum += w;
    }
    if (!(sum > 0.0)) return fail(influence_at(raw, v, 0) + ": every weight of the vertex is zero");
    // Heaviest first (the vertex loops' order of summation); zero weights keep joint 0 of the vertex's heaviest.
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return raw.vertex_weights[v * per + a] > raw.vertex_weights[v * per + b];
    });
    const std::uint32_t heaviest = raw.vertex_joints[v * per + order[0]];
    for (std::size_t k = 0; k < out_per; ++k) {
      if (k < per && raw.vertex_weights[v * per + order[k]] > 0.0F) {
        s.vertex_joints_[v * out_per + k] = static_cast<std::uint16_t>(raw.vertex_joints[v * per + order[k]]);
        s.vertex_weights_[v * out_per + k] = static_cast<float>(raw.vertex_weights[v * per + order[k]] / sum);
      } else {
        s.vertex_joints_[v * out_per + k] = static_cast<std::uint16_t>(heaviest);
      }
    }
  }
  return s;
}

void skinning_matrices(const Skin& skin, std::span<const glm::mat4> model, std::span<glm::mat4> out) noexcept {
  KINEMA_ASSERT(out.size() >= skin.joint_count(), "skinning_matrices: out needs joint_count() matrices");
  const auto joints = skin.joints();
  const auto ibm = skin.inverse_bind();
  for (std::size_t j = 0; j < joints.size(); ++j) out[j] = model[static_cast<std::size_t>(joints[j])] * ibm[j];
}

namespace {

// The skin's per-vertex arrays as raw pointers for the vertex loops (bind normals: nullptr when none).
struct VertexArrays {
  const std::uint16_t* joints;
  const float* weights;
  const glm::vec3* bind;
  const glm::vec3* bind_normals;
};

VertexArrays vertex_arrays(const Skin& skin) noexcept {
  return {skin.vertex_joints().data(), skin.vertex_weights().data(), skin.bind_positions().data(),
          skin.bind_normals().empty() ? nullptr : skin.bind_normals().data()};
}

// Linear blend of N influences per vertex (N fixed: the loop unrolls), the 3x4 part, a column at a
// time in four lanes (core/simd4.h): the weighted sum of the joints' columns, then the point. Each
// lane adds in the scalar order, so every build gives the same bits.
template <int N>
void linear_blend_range(const Skin& skin, const glm::mat4* m, std::size_t begin, std::size_t end, float* pos, float* nrm, int runtime_n) {
  using namespace simd;  // NOLINT(google-build-using-namespace): F4 and its four operations
  const int per = N > 0 ? N : runtime_n;
  const auto [joints, weights, bind, bind_n] = vertex_arrays(skin);
  alignas(16) float out[4];
  for (std::size_t v = begin; v < end; ++v) {
    const std::uint16_t* jv = joints + v * static_cast<std::size_t>(per);
    const float* wv = weights + v * static_cast<std::size_t>(per);
    const float* a0 = &m[jv[0]][0][0];
    const F4 w0 = splat4(wv[0]);
    F4 c0 = mul4(load4(a0), w0), c1 = mul4(load4(a0 + 4), w0), c2 = mul4(load4(a0 + 8), w0), c3 = mul4(load4(a0 + 12), w0);
    for (int k = 1; k < per; ++k) {
      const float* a = &m[jv[k]][0][0];
      const F4 w = splat4(wv[k]);
      c0 = add4(c0, mul4(load4(a), w));
      c1 = add4(c1, mul4(load4(a + 4), w));
      c2 = add4(c2, mul4(load4(a + 8), w));
      c3 = add4(c3, mul4(load4(a + 12), w));
    }
    const glm::vec3 p = bind[v];
    store4(out, add4(add4(add4(mul4(c0, splat4(p.x)), mul4(c1, splat4(p.y))), mul4(c2, splat4(p.z))), c3));
    pos[3 * v] = out[0];
    pos[3 * v + 1] = out[1];
    pos[3 * v + 2] = out[2];
    if (nrm != nullptr && bind_n != nullptr) {
      const glm::vec3 b = bind_n[v];
      store4(out, add4(add4(mul4(c0, splat4(b.x)), mul4(c1, splat4(b.y))), mul4(c2, splat4(b.z))));
      glm::vec3 r(out[0], out[1], out[2]);
      const float len2 = glm::dot(r, r);
      r = len2 > 0.0F ? r / std::sqrt(len2) : r;
      nrm[3 * v] = r.x;
      nrm[3 * v + 1] = r.y;
      nrm[3 * v + 2] = r.z;
    }
  }
}

// A skinning matrix as a unit dual quaternion (rotation r, translation t: d = 0.5 (0, t) r) and the
// stretch left over: M3 = R A with R the rotation of the polar decomposition and A symmetric.
struct JointDq {
  glm::quat real;
  glm::quat dual;
  glm::mat3 stretch;           // A (identity for rigid joints)
  glm::mat3 stretch_cofactor;  // cof(A) = det(A) A^-T: normals under the stretch
};

glm::mat3 polar_rotation(const glm::mat3& m) {
  // Higham's iteration R <- (R + R^-T) / 2 converges quadratically from M to the rotation.
  glm::mat3 r = m;
  for (int i = 0; i < 20; ++i) {
    const glm::mat3 next = 0.5F * (r + glm::transpose(glm::inverse(r)));
    float change = 0.0F;
    for (int c = 0; c < 3; ++c) change = std::max(change, glm::length(next[c] - r[c]));
    r = next;
    if (change < 1e-7F) break;
  }
  return r;
}

JointDq to_dual_quaternion(const glm::mat4& m, bool& rigid) {
  JointDq d;
  const glm::mat3 a(m);
  const float e0 = glm::dot(a[0], a[0]) - 1.0F, e1 = glm::dot(a[1], a[1]) - 1.0F, e2 = glm::dot(a[2], a[2]) - 1.0F;
  const float o = std::abs(glm::dot(a[0], a[1])) + std::abs(glm::dot(a[1], a[2])) + std::abs(glm::dot(a[0], a[2]));
  const bool is_rigid = std::abs(e0) < 1e-4F && std::abs(e1) < 1e-4F && std::abs(e2) < 1e-4F && o < 1e-4F && glm::determinant(a) > 0.0F;
  glm::mat3 r = a;
  if (is_rigid) {
    d.stretch = glm::mat3(1.0F);
    d.stretch_cofactor = glm::mat3(1.0F);
  } else {
    rigid = false;
    r = polar_rotation(a);
    d.stretch = glm::transpose(r) * a;
    d.stretch_cofactor = glm::determinant(d.stretch) * glm::transpose(glm::inverse(d.stretch));
  }
  d.real = glm::normalize(glm::quat_cast(r));
  const glm::vec3 t(m[3]);
  d.dual = 0.5F * (glm::quat(0.0F, t.x, t.y, t.z) * d.real);
  return d;
}

// The joints' rotation and dual parts side by side (8 floats a joint, what every influence reads),
// apart from the stretches that only scaled joints need.
struct JointDqPair {
  glm::quat real;
  glm::quat dual;
};

// Dual quaternion blend of N influences per vertex (N fixed: the loop unrolls; 0: runtime_n), Rigid
// when no joint has a stretch.
template <int N, bool Rigid>
void dual_quaternion_range(const Skin& skin, const JointDqPair* dq, const JointDq* full, std::size_t begin, std::size_t end, float* pos,
                           float* nrm, int runtime_n) {
  const int per = N > 0 ? N : runtime_n;
  const auto [joints, weights, bind, bind_n] = vertex_arrays(skin);
  for (std::size_t v = begin; v < end; ++v) {
    const std::uint16_t* jv = joints + v * static_cast<std::size_t>(per);
    const float* wv = weights + v * static_cast<std::size_t>(per);
    const glm::quat pivot = dq[jv[0]].real;
    glm::quat b0(0.0F, 0.0F, 0.0F, 0.0F), be(0.0F, 0.0F, 0.0F, 0.0F);
    glm::mat3 stretch(0.0F), cof(0.0F);
    for (int k = 0; k < per; ++k) {
      const JointDqPair& j = dq[jv[k]];
      // The shortest path: each joint's quaternion turned to the first joint's hemisphere.
      const float w = glm::dot(j.real, pivot) < 0.0F ? -wv[k] : wv[k];
      b0 = b0 + w * j.real;
      be = be + w * j.dual;
      if constexpr (!Rigid) {
        stretch += wv[k] * full[jv[k]].stretch;
        cof += wv[k] * full[jv[k]].stretch_cofactor;
      }
    }
    const float len = std::sqrt(glm::dot(b0, b0));
    b0 = b0 / len;
    be = be / len;
    // Translation of the normalised blend: t = 2 (be * conj(b0)), the part of be orthogonal to b0 dropped.
    const glm::vec3 r(b0.x, b0.y, b0.z);
    const glm::vec3 e(be.x, be.y, be.z);
    const glm::vec3 t = 2.0F * (b0.w * e - be.w * r + glm::cross(r, e));
    glm::vec3 p = bind[v];
    if constexpr (!Rigid) p = stretch * p;
    const glm::vec3 q = b0 * p + t;
    pos[3 * v] = q.x;
    pos[3 * v + 1] = q.y;
    pos[3 * v + 2] = q.z;
    if (nrm != nullptr && bind_n != nullptr) {
      glm::vec3 n = bind_n[v];
      if constexpr (!Rigid) n = cof * n;
      n = b0 * n;
      const float len2 = glm::dot(n, n);
      n = len2 > 0.0F ? n / std::sqrt(len2) : n;
      nrm[3 * v] = n.x;
      nrm[3 * v + 1] = n.y;
      nrm[3 * v + 2] = n.z;
    }
  }
}

template <bool Rigid>
void dual_quaternion_any(const Skin& skin, const JointDqPair* dq, const JointDq* full, std::size_t b, std::size_t e, float* pos, float* nrm) {
  const int per = skin.influences();
  if (per == 4) dual_quaternion_range<4, Rigid>(skin, dq, full, b, e, pos, nrm, 4);
  else if (per == 8) dual_quaternion_range<8, Rigid>(skin, dq, full, b, e, pos, nrm, 8);
  else dual_quaternion_range<0, Rigid>(skin, dq, full, b, e, pos, nrm, per);
}

}  // namespace

void skin_vertices(const Skin& skin, SkinningMethod method, std::span<const glm::mat4> matrices, std::span<float> positions,
                   std::span<float> normals, TaskSystem* tasks) {
  const std::size_t n = skin.vertex_count();
  KINEMA_ASSERT(matrices.size() >= skin.joint_count(), "skin_vertices: matrices need joint_count() entries");
  KINEMA_ASSERT(positions.size() >= 3 * n, "skin_vertices: positions need 3 floats per vertex");
  KINEMA_ASSERT(normals.empty() || normals.size() >= 3 * n, "skin_vertices: normals need 3 floats per vertex");
  float* pos = positions.data();
  float* nrm = normals.empty() || skin.bind_normals().empty() ? nullptr : normals.data();
  const std::size_t grain = 2048;
  const auto run = [&](const TaskSystem::RangeFn& fn) {
    if (tasks != nullptr && tasks->thread_count() > 1 && n > grain) tasks->parallel_for(n, grain, fn);
    else fn(0, n);
  };
  if (method == SkinningMethod::LinearBlend) {
    const glm::mat4* m = matrices.data();
    const int per = skin.influences();
    run([&](std::size_t b, std::size_t e) {
      if (per == 4) linear_blend_range<4>(skin, m, b, e, pos, nrm, 4);
      else if (per == 8) linear_blend_range<8>(skin, m, b, e, pos, nrm, 8);
      else linear_blend_range<0>(skin, m, b, e, pos, nrm, per);
    });
    return;
  }
  // Dual quaternions: the joints converted once a call (a few dozen), then the vertices. The
  // conversions go to this thread's scratch, which grows once and is then reused (no allocation a
  // frame).
  thread_local std::vector<JointDq> full;
  thread_local std::vector<JointDqPair> dq;
  full.resize(skin.joint_count());
  dq.resize(skin.joint_count());
  bool rigid = true;
  for (std::size_t j = 0; j < dq.size(); ++j) {
    full[j] = to_dual_quaternion(matrices[j], rigid);
    dq[j] = {full[j].real, full[j].dual};
  }
  const JointDqPair* pairs = dq.data();
  const JointDq* stretches = full.data();
  if (rigid) run([&](std::size_t b, std::size_t e) { dual_quaternion_any<true>(skin, pairs, stretches, b, e, pos, nrm); });
  else run([&](std::size_t b, std::size_t e) { dual_quaternion_any<false>(skin, pairs, stretches, b, e, pos, nrm); });
}

}  // namespace kinema::skeleton
