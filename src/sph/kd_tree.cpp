// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// nanoflann's k-d tree (Debian's libnanoflann-dev) behind the common interface. nanoflann measures
// squared distances with L2_Simple_Adaptor, ((0 + dx^2) + dy^2) + dz^2 with dx = query - point,
// which is bit for bit the sum the other structures compute, and keeps a point when that is below
// the squared radius: the same strict test. Its own radiusSearch builds (index, distance) pairs and
// sorts them; the result set here appends indices straight to Kinema's lists.
#include <cmath>
#include <limits>
#include <string>

#include <nanoflann.hpp>

#include "kinema/core/format.h"
#include "sph/search_common.h"

namespace kinema::sph {

namespace {

struct ColumnsAdaptor {
  PointSet p;
  [[nodiscard]] std::size_t kdtree_get_point_count() const noexcept { return p.count; }
  [[nodiscard]] float kdtree_get_pt(std::uint32_t i, std::size_t dim) const noexcept {
    return dim == 0 ? p.x[i] : (dim == 1 ? p.y[i] : p.z[i]);
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const noexcept {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, ColumnsAdaptor, float, std::uint32_t>,
                                                 ColumnsAdaptor, 3, std::uint32_t>;

// A nanoflann result set that appends to a chunk's buffer.
struct AppendSet {
  float radius2;
  std::uint32_t self;
  detail::ChunkOut* out;
  std::uint32_t found = 0;
  void init() noexcept {}
  void clear() noexcept { found = 0; }
  [[nodiscard]] std::size_t size() const noexcept { return found; }
  [[nodiscard]] bool full() const noexcept { return true; }
  [[nodiscard]] float worstDist() const noexcept { return radius2; }
  bool addPoint(float dist, std::uint32_t index) {
    if (dist < radius2 && index != self) {
      out->ensure(1);
      out->buf[out->len++] = index;
      ++found;
    }
    return true;
  }
};

}  // namespace

struct KdTree::Index {
  ColumnsAdaptor points;
  std::unique_ptr<Tree> tree;
};

KdTree::KdTree() : index_(std::make_unique<Index>()) {}
KdTree::~KdTree() = default;

Status KdTree::build(PointSet points, float radius, TaskSystem* /*tasks*/) {
  if (!(radius > 0.0F) || !std::isfinite(radius)) return fail("search radius: expected > 0 m, found " + to_text(radius));
  const std::uint32_t bad = detail::first_non_finite(points);
  if (bad < points.count) return fail("point " + std::to_string(bad) + ": a coordinate is not finite");
  radius_ = radius;
  index_->tree.reset();
  index_->points.p = points;
  index_->tree = std::make_unique<Tree>(3, index_->points, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  return {};
}

void KdTree::find_all(NeighbourLists& out, TaskSystem* tasks) const { search(index_->points.p, true, out, tasks); }

void KdTree::find(PointSet queries, NeighbourLists& out, TaskSystem* tasks) const { search(queries, false, out, tasks); }

// Query i's neighbours among the indexed points (without point i itself when skip_self).
void KdTree::search(PointSet queries, bool skip_self, NeighbourLists& out, TaskSystem* tasks) const {
  const float r2 = radius_ * radius_;
  const nanoflann::SearchParams params(32, 0.0F, false);
  const bool empty = index_->points.p.count == 0;
  constexpr std::size_t kGrain = 2048;
  detail::answer(out, tasks, queries.count, queries.count, kGrain, [&](std::size_t begin, std::size_t end, detail::ChunkWriter& w) {
    for (std::size_t q = begin; q < end; ++q) {
      const auto i = static_cast<std::uint32_t>(q);
      w.start(i);
      AppendSet set{r2, skip_self ? i : std::numeric_limits<std::uint32_t>::max(), &w.out};
      const float point[3] = {queries.x[i], queries.y[i], queries.z[i]};
      if (!empty) index_->tree->findNeighbors(set, point, params);
      w.set_count(i, set.found);
    }
  });
}

}  // namespace kinema::sph
