// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "sph/search_common.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "kinema/core/assert.h"
#include "particles/vectorise.h"

namespace kinema::sph {

void NeighbourLists::reset(std::uint32_t queries, std::size_t chunks) {
  begin_.resize(queries);
  count_.resize(queries);
  chunk_of_.resize(queries);
  if (chunks_.size() < chunks) chunks_.resize(chunks);
  chunk_len_.assign(chunks, 0);
}

void NeighbourLists::join(TaskSystem* tasks) {
  const std::size_t chunks = chunk_len_.size();
  std::vector<std::size_t> base(chunks + 1, 0);
  for (std::size_t c = 0; c < chunks; ++c) base[c + 1] = base[c] + chunk_len_[c];
  KINEMA_ASSERT(base[chunks] < (std::size_t{1} << 32U), "neighbour lists hold more than 2^32 entries");
  indices_.resize(base[chunks] + kSlack);
  std::fill(indices_.end() - kSlack, indices_.end(), 0U);
  detail::for_chunks(tasks, chunks, 1, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      if (chunk_len_[c] != 0) std::memcpy(indices_.data() + base[c], chunks_[c].data(), chunk_len_[c] * sizeof(std::uint32_t));
    }
  });
  const auto queries = static_cast<std::uint32_t>(begin_.size());
  detail::for_chunks(tasks, queries, 1U << 16U, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) begin_[i] += static_cast<std::uint32_t>(base[chunk_of_[i]]);
  });
}

std::string_view to_string(NeighbourStructure s) noexcept {
  switch (s) {
    case NeighbourStructure::HashedGrid: return "grid";
    case NeighbourStructure::KdTree: return "kdtree";
    case NeighbourStructure::Octree: return "octree";
  }
  return "grid";
}

bool structure_from_string(std::string_view name, NeighbourStructure& s) noexcept {
  if (name == "grid" || name == "hashed-grid") {
    s = NeighbourStructure::HashedGrid;
  } else if (name == "kdtree" || name == "kd-tree") {
    s = NeighbourStructure::KdTree;
  } else if (name == "octree") {
    s = NeighbourStructure::Octree;
  } else {
    return false;
  }
  return true;
}

std::unique_ptr<NeighbourSearch> make_neighbour_search(NeighbourStructure kind) {
  switch (kind) {
    case NeighbourStructure::KdTree: return std::make_unique<KdTree>();
    case NeighbourStructure::Octree: return std::make_unique<Octree>();
    case NeighbourStructure::HashedGrid: break;
  }
  return std::make_unique<HashedGrid>();
}

namespace {
void brute_force(PointSet p, PointSet q, float radius, NeighbourLists& out, bool skip_self) {
  const float r2 = radius * radius;
  detail::answer(out, nullptr, q.count, q.count, std::max<std::size_t>(q.count, 1),
                 [&](std::size_t begin, std::size_t end, detail::ChunkWriter& w) {
                   for (auto i = static_cast<std::uint32_t>(begin); i < end; ++i) {
                     w.start(i);
                     std::uint32_t found = 0;
                     for (std::uint32_t j = 0; j < p.count; ++j) {
                       if (skip_self && j == i) continue;
                       const float dx = q.x[i] - p.x[j];
                       const float dy = q.y[i] - p.y[j];
                       const float dz = q.z[i] - p.z[j];
                       if (dx * dx + dy * dy + dz * dz < r2) {
                         w.out.ensure(1);
                         w.out.buf[w.out.len++] = j;
                         ++found;
                       }
                     }
                     w.set_count(i, found);
                   }
                 });
}
}  // namespace

void brute_force_neighbours(PointSet points, float radius, NeighbourLists& out) {
  brute_force(points, points, radius, out, true);
}

void brute_force_neighbours(PointSet points, PointSet queries, float radius, NeighbourLists& out) {
  brute_force(points, queries, radius, out, false);
}

}  // namespace kinema::sph

namespace kinema::sph::detail {

namespace {

// One byte per candidate: 1 when it is within the radius. A loop of its own with restrict
// parameters (GCC honours restrict only there), compiled for AVX2 beside the baseline.
KINEMA_WIDE_CLONES void hit_mask(const float* __restrict cx, const float* __restrict cy, const float* __restrict cz,
                                 std::uint8_t* __restrict hit, std::uint32_t n, float qx, float qy, float qz, float r2) {
  for (std::uint32_t k = 0; k < n; ++k) {
    const float dx = qx - cx[k];
    const float dy = qy - cy[k];
    const float dz = qz - cz[k];
    hit[k] = static_cast<std::uint8_t>(dx * dx + dy * dy + dz * dz < r2);
  }
}

}  // namespace

std::uint32_t collect(Candidates& c, float qx, float qy, float qz, float r2, std::uint32_t self, ChunkOut& out) {
  const std::uint32_t padded = (c.n + Candidates::kPad - 1) / Candidates::kPad * Candidates::kPad;
  std::uint8_t* hit = c.hit.data();
  hit_mask(c.x.data(), c.y.data(), c.z.data(), hit, padded, qx, qy, qz, r2);
  out.ensure(c.n);
  std::uint32_t* dst = out.buf.data() + out.len;
  std::uint32_t found = 0;
  for (std::uint32_t k = 0; k < padded; k += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, hit + k, sizeof w);
    while (w != 0) {
      const std::uint32_t id = c.id[k + (static_cast<std::uint32_t>(std::countr_zero(w)) >> 3U)];
      dst[found] = id;
      found += static_cast<std::uint32_t>(id != self);
      w &= w - 1;
    }
  }
  out.len += found;
  return found;
}

std::uint32_t first_non_finite(PointSet p) noexcept {
  for (std::uint32_t i = 0; i < p.count; ++i) {
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.z[i])) return i;
  }
  return p.count;
}

}  // namespace kinema::sph::detail
