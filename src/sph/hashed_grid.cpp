// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The compact hashed grid (Ihmsen et al. 2011). Cells are the search radius wide (a hair wider, so
// that float rounding of a coordinate can never put two points within the radius two cells apart),
// anchored at the world origin; a point's cell is computed in double, so its index is exact for any
// coordinate a float holds. Cell coordinates are taken relative to an origin snapped to a multiple
// of the Z curve's block size, so that the curve order of cells does not change when the fluid's
// bounding box moves by a cell: after the fluid has permuted its columns into curve order once, later
// builds mostly find them still in order and sort nothing.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "kinema/core/format.h"
#include "sph/search_common.h"

namespace kinema::sph {

namespace {

constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
constexpr int kMaxBits = 20;  // cells per axis: at most 2^20

std::uint64_t hash_slot(std::uint64_t key, std::uint64_t mask) noexcept {
  return ((key * 0x9E3779B97F4A7C15ULL) >> 20U) & mask;
}

struct CellRange {
  std::int64_t lo[3], hi[3];
  std::uint32_t bad;
};

}  // namespace

struct HashedGrid::Cells {
  const HashedGrid& g;
  const float* px;
  const float* py;
  const float* pz;
  const std::uint32_t* ids;  // original index of each sorted point, or null when the input was sorted

  /// The points in curve order: the input itself when it was sorted, else the sorted copies.
  static Cells of(const HashedGrid& g) {
    if (g.sorted_input_) return {g, g.input_.x, g.input_.y, g.input_.z, nullptr};
    return {g, g.sx_.data(), g.sy_.data(), g.sz_.data(), g.order_.data()};
  }

  [[nodiscard]] std::uint32_t find_cell(std::uint64_t key) const noexcept {
    std::uint64_t slot = hash_slot(key, g.table_mask_);
    while (true) {
      const std::uint64_t k = g.table_key_[slot];
      if (k == key) return g.table_cell_[slot];
      if (k == kEmpty) return std::numeric_limits<std::uint32_t>::max();
      slot = (slot + 1) & g.table_mask_;
    }
  }
  /// Gathers the points of the 27 cells around cell coordinates (x, y, z).
  void gather(std::int64_t x, std::int64_t y, std::int64_t z, detail::Candidates& c) const {
    c.clear();
    const std::int64_t side = std::int64_t{1} << static_cast<unsigned>(g.bits_);
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      const std::int64_t cz = z + dz;
      if (cz < 0 || cz >= side) continue;
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t cy = y + dy;
        if (cy < 0 || cy >= side) continue;
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t cx = x + dx;
          if (cx < 0 || cx >= side) continue;
          const std::uint32_t cell = find_cell(detail::morton3(static_cast<std::uint32_t>(cx), static_cast<std::uint32_t>(cy),
                                                               static_cast<std::uint32_t>(cz)));
          if (cell == std::numeric_limits<std::uint32_t>::max()) continue;
          c.append(px, py, pz, ids, g.cell_start_[cell], g.cell_start_[cell + 1]);
        }
      }
    }
    c.finish();
  }
};

Status HashedGrid::build(PointSet points, float radius, TaskSystem* tasks) {
  if (!(radius > 0.0F) || !std::isfinite(radius)) return fail("search radius: expected > 0 m, found " + to_text(radius));
  input_ = points;
  radius_ = radius;
  const double cell = static_cast<double>(radius) * (1.0 + 1.0e-5);
  inv_cell_ = 1.0 / cell;
  const std::uint32_t n = points.count;
  cell_key_.clear();
  cell_start_.assign(1, 0);
  order_.clear();
  sorted_input_ = true;
  if (n == 0) {
    table_key_.assign(2, kEmpty);
    table_cell_.assign(2, 0);
    table_mask_ = 1;
    bits_ = 1;
    return {};
  }

  // Pass 1: the range of cell coordinates (and the first coordinate that is not finite).
  constexpr std::size_t kGrain = 1U << 15U;
  const std::size_t chunks = (n + kGrain - 1) / kGrain;
  std::vector<CellRange> ranges(chunks);
  const double inv = inv_cell_;
  detail::for_chunks(tasks, n, kGrain, [&](std::size_t c, std::size_t begin, std::size_t end) {
    CellRange r{{std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::max(),
                 std::numeric_limits<std::int64_t>::max()},
                {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::min(),
                 std::numeric_limits<std::int64_t>::min()},
                n};
    const float* cols[3] = {points.x, points.y, points.z};
    for (int a = 0; a < 3; ++a) {
      const float* v = cols[a];
      float lo = std::numeric_limits<float>::infinity();
      float hi = -std::numeric_limits<float>::infinity();
      bool finite = true;
      for (std::size_t i = begin; i < end; ++i) {
        lo = std::min(lo, v[i]);
        hi = std::max(hi, v[i]);
        finite = finite & (v[i] - v[i] == 0.0F);  // false for NaN and infinities
      }
      if (!finite) {
        for (std::size_t i = begin; i < end; ++i) {
          if (!std::isfinite(v[i])) {
            r.bad = std::min(r.bad, static_cast<std::uint32_t>(i));
            break;
          }
        }
        lo = hi = 0.0F;
      }
      r.lo[a] = static_cast<std::int64_t>(std::floor(static_cast<double>(lo) * inv));
      r.hi[a] = static_cast<std::int64_t>(std::floor(static_cast<double>(hi) * inv));
    }
    ranges[c] = r;
  });
  CellRange all = ranges[0];
  for (const CellRange& r : ranges) {
    for (int a = 0; a < 3; ++a) {
      all.lo[a] = std::min(all.lo[a], r.lo[a]);
      all.hi[a] = std::max(all.hi[a], r.hi[a]);
    }
    all.bad = std::min(all.bad, r.bad);
  }
  if (all.bad < n) return fail("point " + std::to_string(all.bad) + ": a coordinate is not finite");
  std::int64_t extent = 1;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, all.hi[a] - all.lo[a] + 1);
  if (extent > (std::int64_t{1} << kMaxBits)) {
    return fail("the points spread over " + std::to_string(extent) + " search radii (" +
                to_text(static_cast<double>(extent) * cell) + " m); at most 2^20 are allowed");
  }
  int bits = 1;
  while ((std::int64_t{1} << static_cast<unsigned>(bits)) < extent) ++bits;
  // An aligned block holding the range, two sizes up at most (no aligned block straddles a boundary
  // of a bigger one: a range across one falls back to its own corner as the origin). The bias keeps
  // the world origin off the boundaries of big blocks.
  constexpr std::int64_t kBias = (std::int64_t{3} << 28U) + 12345;
  bool aligned = false;
  for (int b = bits; b <= std::min(bits + 2, 21) && !aligned; ++b) {
    const std::int64_t block = std::int64_t{1} << static_cast<unsigned>(b);
    aligned = true;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t lo = all.lo[a] + kBias;
      origin_[a] = (lo >= 0 ? lo / block : -((-lo + block - 1) / block)) * block - kBias;
      aligned = aligned && all.hi[a] - origin_[a] < block;
    }
    if (aligned) bits = b;
  }
  if (!aligned) {
    for (int a = 0; a < 3; ++a) origin_[a] = all.lo[a];
  }
  bits_ = bits;

  // Pass 2: Morton keys, and whether they already ascend.
  key_.resize(n);
  std::vector<std::uint8_t> ascending(chunks, 1);
  const std::int64_t ox = origin_[0], oy = origin_[1], oz = origin_[2];
  detail::for_chunks(tasks, n, kGrain, [&](std::size_t c, std::size_t begin, std::size_t end) {
    std::uint64_t prev = 0;
    bool up = true;
    for (std::size_t i = begin; i < end; ++i) {
      const auto cx = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(static_cast<double>(points.x[i]) * inv)) - ox);
      const auto cy = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(static_cast<double>(points.y[i]) * inv)) - oy);
      const auto cz = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(static_cast<double>(points.z[i]) * inv)) - oz);
      const std::uint64_t k = detail::morton3(cx, cy, cz);
      up = up && (i == begin || k >= prev);
      prev = k;
      key_[i] = k;
    }
    ascending[c] = static_cast<std::uint8_t>(up);
  });
  for (std::size_t c = 0; c < chunks; ++c) {
    sorted_input_ = sorted_input_ && ascending[c] != 0 && (c == 0 || key_[c * kGrain - 1] <= key_[c * kGrain]);
  }

  if (!sorted_input_) {
    order_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) order_[i] = i;
    radix_sort(key_, order_, 3 * bits_, key_scratch_, order_scratch_);
    sx_.resize(n);
    sy_.resize(n);
    sz_.resize(n);
    detail::for_chunks(tasks, n, kGrain, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t i = order_[k];
        sx_[k] = points.x[i];
        sy_[k] = points.y[i];
        sz_[k] = points.z[i];
      }
    });
  }

  // Occupied cells in curve order, and the hash table over them.
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i == 0 || key_[i] != key_[i - 1]) {
      if (i != 0) cell_start_.push_back(i);
      cell_key_.push_back(key_[i]);
    }
  }
  cell_start_.push_back(n);
  std::uint64_t size = 2;
  while (size < 2 * cell_key_.size()) size *= 2;
  table_mask_ = size - 1;
  table_key_.assign(size, kEmpty);
  table_cell_.resize(size);
  for (std::uint32_t c = 0; c < cell_key_.size(); ++c) {
    std::uint64_t slot = hash_slot(cell_key_[c], table_mask_);
    while (table_key_[slot] != kEmpty) slot = (slot + 1) & table_mask_;
    table_key_[slot] = cell_key_[c];
    table_cell_[slot] = c;
  }
  return {};
}

void HashedGrid::find_all(NeighbourLists& out, TaskSystem* tasks) const {
  const Cells view = Cells::of(*this);
  const float r2 = radius_ * radius_;
  constexpr std::size_t kGrain = 256;  // cells per chunk
  detail::answer(out, tasks, input_.count, cell_key_.size(), kGrain, [&](std::size_t begin, std::size_t end, detail::ChunkWriter& w) {
    thread_local detail::Candidates cand;
    for (std::size_t c = begin; c < end; ++c) {
      const std::uint64_t key = cell_key_[c];
      view.gather(detail::compact3(key), detail::compact3(key >> 1U), detail::compact3(key >> 2U), cand);
      for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
        const std::uint32_t self = view.ids != nullptr ? view.ids[s] : s;
        w.start(self);
        w.set_count(self, detail::collect(cand, view.px[s], view.py[s], view.pz[s], r2, self, w.out));
      }
    }
  });
}

void HashedGrid::find(PointSet queries, NeighbourLists& out, TaskSystem* tasks) const {
  const Cells view = Cells::of(*this);
  const float r2 = radius_ * radius_;
  const double inv = inv_cell_;
  const auto side = static_cast<double>(std::int64_t{1} << static_cast<unsigned>(bits_));
  constexpr std::size_t kGrain = 2048;
  detail::answer(out, tasks, queries.count, queries.count, kGrain, [&](std::size_t begin, std::size_t end, detail::ChunkWriter& w) {
    thread_local detail::Candidates cand;
    std::int64_t last[3] = {std::numeric_limits<std::int64_t>::min(), 0, 0};
    for (std::size_t q = begin; q < end; ++q) {
      const auto i = static_cast<std::uint32_t>(q);
      w.start(i);
      if (input_.count == 0) continue;
      const double fx = std::floor(static_cast<double>(queries.x[i]) * inv) - static_cast<double>(origin_[0]);
      const double fy = std::floor(static_cast<double>(queries.y[i]) * inv) - static_cast<double>(origin_[1]);
      const double fz = std::floor(static_cast<double>(queries.z[i]) * inv) - static_cast<double>(origin_[2]);
      if (!(fx >= -1.0 && fx <= side && fy >= -1.0 && fy <= side && fz >= -1.0 && fz <= side)) continue;
      const std::int64_t c[3] = {static_cast<std::int64_t>(fx), static_cast<std::int64_t>(fy), static_cast<std::int64_t>(fz)};
      if (c[0] != last[0] || c[1] != last[1] || c[2] != last[2]) {
        view.gather(c[0], c[1], c[2], cand);
        last[0] = c[0];
        last[1] = c[1];
        last[2] = c[2];
      }
      w.set_count(i, detail::collect(cand, queries.x[i], queries.y[i], queries.z[i], r2, std::numeric_limits<std::uint32_t>::max(), w.out));
    }
  });
}

}  // namespace kinema::sph
