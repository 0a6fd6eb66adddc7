// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/skeleton.h"

#include <cmath>
#include <unordered_map>

#include "kinema/core/math.h"

namespace kinema::skeleton {
namespace {

std::string joint_label(const RawSkeleton& raw, std::size_t i) {
  const std::string& name = raw.joints[i].name;
  return "joints[" + std::to_string(i) + "]" + (name.empty() ? "" : " (" + name + ")");
}


}  // namespace

Result<Skeleton> Skeleton::build(const RawSkeleton& raw) {
  const std::size_t n = raw.joints.size();
  if (n > 65535) return fail("joints: " + std::to_string(n) + " joints, at most 65535");
  std::unordered_map<std::string, std::size_t> by_name;
  std::vector<std::vector<int>> children(n);
  std::vector<int> roots;
  for (std::size_t i = 0; i < n; ++i) {
    const RawJoint& j = raw.joints[i];
    const std::string at = joint_label(raw, i);
    if (j.parent < -1 || j.parent >= static_cast<int>(n)) {
      return fail(at + ": parent " + std::to_string(j.parent) + " is out of range (the skeleton has " + std::to_string(n) +
                  " joints; -1 for a root)");
    }
    if (!j.name.empty()) {
      auto [it, fresh] = by_name.emplace(j.name, i);
      if (!fresh) return fail(at + ": the name \"" + j.name + "\" is also joints[" + std::to_string(it->second) + "]'s");
    }
    if (!finite(j.rest.translation)) return fail(at + ": rest translation is not finite");
    if (!finite(j.rest.scale)) return fail(at + ": rest scale is not finite");
    const glm::quat& q = j.rest.rotation;
    const float len = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (!std::isfinite(len) || len < 1e-6F) return fail(at + ": rest rotation is not a finite, non-zero quaternion");
    if (j.parent < 0) roots.push_back(static_cast<int>(i));
    else children[static_cast<std::size_t>(j.parent)].push_back(static_cast<int>(i));
  }
  // Depth-first from each root in input order, children in input order; a joint never reached hangs
  // from a cycle (every joint has one parent, so a chain that never ends at -1 loops).
  Skeleton s;
  s.raw_index_.reserve(n);
  std::vector<int> new_index(n, -1);
  std::vector<int> stack;
  for (int r : roots) {
    stack.push_back(r);
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      new_index[static_cast<std::size_t>(j)] = static_cast<int>(s.raw_index_.size());
      s.raw_index_.push_back(j);
      const auto& c = children[static_cast<std::size_t>(j)];
      for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
    }
  }
  if (s.raw_index_.size() != n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (new_index[i] < 0) {
        // Walk up to find a joint on the loop itself.
        std::vector<char> seen(n, 0);
        std::size_t k = i;
        while (!seen[k]) {
          seen[k] = 1;
          k = static_cast<std::size_t>(raw.joints[k].parent);
        }
        std::string loop = joint_label(raw, k);
        for (std::size_t m = static_cast<std::size_t>(raw.joints[k].parent); m != k; m = static_cast<std::size_t>(raw.joints[m].parent)) {
          loop += " -> " + joint_label(raw, m);
        }
        return fail(joint_label(raw, k) + ": its parents form a cycle (" + loop + " -> " + joint_label(raw, k) + ")");
      }
    }
  }
  s.names_.resize(n);
  s.parents_.resize(n);
  s.node_index_.resize(n);
  s.rest_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const RawJoint& j = raw.joints[static_cast<std::size_t>(s.raw_index_[i])];
    s.names_[i] = j.name;
    s.parents_[i] = j.parent < 0 ? -1 : new_index[static_cast<std::size_t>(j.parent)];
    s.node_index_[i] = j.node_index;
    JointTransform t = j.rest;
    t.rotation = glm::normalize(t.rotation);
    s.rest_.set(i, t);
  }
  s.subtree_end_.resize(n);
  for (std::size_t i = n; i-- > 0;) {
    s.subtree_end_[i] = std::max(s.subtree_end_[i], static_cast<int>(i) + 1);
    if (s.parents_[i] >= 0) {
      int& e = s.subtree_end_[static_cast<std::size_t>(s.parents_[i])];
      e = std::max(e, s.subtree_end_[i]);
    }
  }
  return s;
}

int Skeleton::find(std::string_view name) const noexcept {
  if (name.empty()) return -1;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int Skeleton::find_node(int node_index) const noexcept {
  if (node_index < 0) return -1;
  for (std::size_t i = 0; i < node_index_.size(); ++i) {
    if (node_index_[i] == node_index) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace kinema::skeleton
