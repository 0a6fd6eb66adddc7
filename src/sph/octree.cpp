// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// A point octree built on the Morton order of the points (10 levels, 1024 cells a side over the
// bounding cube): a node's points are a contiguous run of the sorted points, its children the runs
// that share one more octal digit. Nodes keep the tight bounds of their points. A search gathers
// the points of every leaf whose bounds come within the radius (by a box test widened by a relative
// 1e-4, so that rounding never drops a leaf) and tests them with the common distance loop; find_all
// does this once per leaf for all the leaf's points.
#include <cmath>
#include <limits>
#include <string>

#include "kinema/core/format.h"
#include "sph/search_common.h"

namespace kinema::sph {

namespace {

constexpr int kLevels = 10;

struct Box {
  float lo[3], hi[3];
};

bool overlaps(const Octree::Node& n, const Box& b) noexcept {
  return n.lo[0] <= b.hi[0] && n.hi[0] >= b.lo[0] && n.lo[1] <= b.hi[1] && n.hi[1] >= b.lo[1] && n.lo[2] <= b.hi[2] &&
         n.hi[2] >= b.lo[2];
}

}  // namespace

Status Octree::build(PointSet points, float radius, TaskSystem* tasks) {
  if (!(radius > 0.0F) || !std::isfinite(radius)) return fail("search radius: expected > 0 m, found " + to_text(radius));
  const std::uint32_t bad = detail::first_non_finite(points);
  if (bad < points.count) return fail("point " + std::to_string(bad) + ": a coordinate is not finite");
  radius_ = radius;
  const std::uint32_t n = points.count;
  nodes_.clear();
  leaves_.clear();
  float lo[3] = {0.0F, 0.0F, 0.0F};
  float hi[3] = {0.0F, 0.0F, 0.0F};
  if (n != 0) {
    const float* cols[3] = {points.x, points.y, points.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = hi[a] = cols[a][0];
      for (std::uint32_t i = 1; i < n; ++i) {
        lo[a] = std::min(lo[a], cols[a][i]);
        hi[a] = std::max(hi[a], cols[a][i]);
      }
    }
  }
  const double side = std::max({static_cast<double>(hi[0]) - lo[0], static_cast<double>(hi[1]) - lo[1],
                                static_cast<double>(hi[2]) - lo[2], 1.0e-30});
  const double scale = static_cast<double>(1U << static_cast<unsigned>(kLevels)) / (side * (1.0 + 1.0e-6));
  key_.resize(n);
  order_.resize(n);
  detail::for_chunks(tasks, n, 1U << 15U, [&](std::size_t, std::size_t begin, std::size_t end) {
    constexpr double kTop = (1U << static_cast<unsigned>(kLevels)) - 1;
    for (std::size_t i = begin; i < end; ++i) {
      const double fx = std::min(kTop, std::floor((static_cast<double>(points.x[i]) - lo[0]) * scale));
      const double fy = std::min(kTop, std::floor((static_cast<double>(points.y[i]) - lo[1]) * scale));
      const double fz = std::min(kTop, std::floor((static_cast<double>(points.z[i]) - lo[2]) * scale));
      key_[i] = detail::morton3(static_cast<std::uint32_t>(fx), static_cast<std::uint32_t>(fy), static_cast<std::uint32_t>(fz));
      order_[i] = static_cast<std::uint32_t>(i);
    }
  });
  radix_sort(key_, order_, 3 * kLevels, key_scratch_, order_scratch_);
  sx_.resize(n);
  sy_.resize(n);
  sz_.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    sx_[k] = points.x[order_[k]];
    sy_[k] = points.y[order_[k]];
    sz_[k] = points.z[order_[k]];
  }
  nodes_.emplace_back();
  nodes_[0].lo[0] = nodes_[0].lo[1] = nodes_[0].lo[2] = std::numeric_limits<float>::infinity();
  nodes_[0].hi[0] = nodes_[0].hi[1] = nodes_[0].hi[2] = -std::numeric_limits<float>::infinity();
  if (n != 0) {
    nodes_.reserve(2 * (n / kLeafSize + 1) + 16);
    build_node(0, 0, n, 0);
  }
  return {};
}

// Fills node `index`, whose points are [first, end) and whose keys agree on their first `level`
// octal digits. Children get consecutive slots, taken before any of them is filled.
void Octree::build_node(std::uint32_t index, std::uint32_t first, std::uint32_t end, int level) {
  Node node{};
  node.first = first;
  node.end = end;
  for (int a = 0; a < 3; ++a) {
    node.lo[a] = std::numeric_limits<float>::infinity();
    node.hi[a] = -std::numeric_limits<float>::infinity();
  }
  for (std::uint32_t k = first; k < end; ++k) {
    node.lo[0] = std::min(node.lo[0], sx_[k]);
    node.hi[0] = std::max(node.hi[0], sx_[k]);
    node.lo[1] = std::min(node.lo[1], sy_[k]);
    node.hi[1] = std::max(node.hi[1], sy_[k]);
    node.lo[2] = std::min(node.lo[2], sz_[k]);
    node.hi[2] = std::max(node.hi[2], sz_[k]);
  }
  if (end - first <= kLeafSize || level == kLevels) {
    nodes_[index] = node;
    leaves_.push_back(index);
    return;
  }
  const auto shift = static_cast<unsigned>(3 * (kLevels - 1 - level));
  std::uint32_t bounds[9];
  std::uint32_t runs = 0;
  for (std::uint32_t k = first; k < end;) {
    const std::uint64_t digit = (key_[k] >> shift) & 7U;
    std::uint32_t e = k + 1;
    while (e < end && ((key_[e] >> shift) & 7U) == digit) ++e;
    bounds[runs++] = k;
    k = e;
  }
  bounds[runs] = end;
  node.child = static_cast<std::uint32_t>(nodes_.size());
  node.children = runs;
  nodes_[index] = node;
  nodes_.resize(nodes_.size() + runs);
  for (std::uint32_t r = 0; r < runs; ++r) build_node(node.child + r, bounds[r], bounds[r + 1], level + 1);
}

namespace {

// Gathers the points of every leaf under the tree that overlaps box b.
void gather_leaves(const std::vector<Octree::Node>& nodes, const Box& b, const float* x, const float* y, const float* z,
                   const std::uint32_t* ids, detail::Candidates& c) {
  c.clear();
  std::uint32_t stack[8 * 12];
  std::uint32_t top = 0;
  if (overlaps(nodes[0], b)) stack[top++] = 0;
  while (top != 0) {
    const Octree::Node& n = nodes[stack[--top]];
    if (n.children == 0) {
      c.append(x, y, z, ids, n.first, n.end);
      continue;
    }
    for (std::uint32_t k = 0; k < n.children; ++k) {
      if (overlaps(nodes[n.child + k], b)) stack[top++] = n.child + k;
    }
  }
  c.finish();
}

Box around(const float lo[3], const float hi[3], float margin) noexcept {
  return {{lo[0] - margin, lo[1] - margin, lo[2] - margin}, {hi[0] + margin, hi[1] + margin, hi[2] + margin}};
}

}  // namespace

void Octree::find_all(NeighbourLists& out, TaskSystem* tasks) const {
  const float r2 = radius_ * radius_;
  const float margin = radius_ * (1.0F + 1.0e-4F);
  constexpr std::size_t kGrain = 64;  // leaves per chunk
  detail::answer(out, tasks, static_cast<std::uint32_t>(sx_.size()), leaves_.size(), kGrain,
                 [&](std::size_t begin, std::size_t end, detail::ChunkWriter& w) {
                   thread_local detail::Candidates cand;
                   for (std::size_t l = begin; l < end; ++l) {
                     const Node& leaf = nodes_[leaves_[l]];
                     gather_leaves(nodes_, around(leaf.lo, leaf.hi, margin), sx_.data(), sy_.data(), sz_.data(), order_.data(), cand);
                     for (std::uint32_t s = leaf.first; s < leaf.end; ++s) {
                       const std::uint32_t self = order_[s];
                       w.start(self);
                       w.set_count(self, detail::collect(cand, sx_[s], sy_[s], sz_[s], r2, self, w.out));
                     }
                   }
                 });
}

void Octree::find(PointSet queries, NeighbourLists& out, TaskSystem* tasks) const {
  const float r2 = radius_ * radius_;
  const float margin = radius_ * (1.0F + 1.0e-4F);
  const bool empty = sx_.empty();
  constexpr std::size_t kGrain = 2048;
  detail::answer(out, tasks, queries.count, queries.count, kGrain, [&](std::size_t begin, std::size_t end, detail::ChunkWriter& w) {
    thread_local detail::Candidates cand;
    for (std::size_t qi = begin; qi < end; ++qi) {
      const auto i = static_cast<std::uint32_t>(qi);
      w.start(i);
      if (empty) continue;
      const float q[3] = {queries.x[i], queries.y[i], queries.z[i]};
      gather_leaves(nodes_, around(q, q, margin), sx_.data(), sy_.data(), sz_.data(), order_.data(), cand);
      w.set_count(i, detail::collect(cand, q[0], q[1], q[2], r2, std::numeric_limits<std::uint32_t>::max(), w.out));
    }
  });
}

}  // namespace kinema::sph
