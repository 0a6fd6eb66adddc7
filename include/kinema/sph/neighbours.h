// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Fixed-radius neighbour search, the lecture's three structures behind one interface:
//   HashedGrid - a uniform grid of cells of the search radius, stored by compact hashing (Ihmsen,
//                Akinci, Becker and Teschner 2011): only occupied cells exist, found through a hash
//                table; points are sorted along a Z (Morton) curve of their cells, so a cell's points
//                are contiguous and cells near in space are near in memory. The default.
//   KdTree     - nanoflann's k-d tree (Blanco and Rai 2014), with a result set that appends to
//                Kinema's lists instead of building and sorting pairs.
//   Octree     - a point octree over the Morton-sorted points: each node is a contiguous range of
//                the sorted points, leaves hold at most kLeafSize.
// All three answer the same question with the same arithmetic: the points j with
// (q.x - p_j.x)^2 + (q.y - p_j.y)^2 + (q.z - p_j.z)^2 < r^2 in float, summed in that order, so on
// the same data they return exactly the same sets (and the same sets as brute_force_neighbours).
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "kinema/core/result.h"

namespace kinema {
class TaskSystem;
}

namespace kinema::sph {

/// Points as three coordinate columns (metres), such as a particle store's position columns.
struct PointSet {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  std::uint32_t count = 0;
};

/// The answer of a search: for query i, the indices of the indexed points within the radius, in no
/// particular order (find_all leaves each point out of its own list). Reused between searches: its
/// buffers grow to the largest answer and stay.
class NeighbourLists {
 public:
  [[nodiscard]] std::span<const std::uint32_t> of(std::uint32_t i) const noexcept {
    return {indices_.data() + begin_[i], count_[i]};
  }
  [[nodiscard]] std::uint32_t count(std::uint32_t i) const noexcept { return count_[i]; }
  /// Queries answered.
  [[nodiscard]] std::uint32_t size() const noexcept { return static_cast<std::uint32_t>(count_.size()); }
  /// Neighbours in all lists.
  [[nodiscard]] std::uint64_t total() const noexcept { return indices_.size() > kSlack ? indices_.size() - kSlack : 0; }
  /// Every list may be read up to this many entries past its end (the next list's, or zeros after the
  /// last): a reader going four at a time needs no tail loop.
  static constexpr std::uint32_t kSlack = 3;

  // For the structures that fill it: per query a start into indices_ and a count; per chunk of the
  // parallel loop a buffer of its own, joined into indices_ at the end.
  void reset(std::uint32_t queries, std::size_t chunks);
  void join(TaskSystem* tasks);
  std::vector<std::uint32_t> begin_, count_, indices_;
  std::vector<std::uint32_t> chunk_of_;  // per query: the chunk that wrote its list
  std::vector<std::vector<std::uint32_t>> chunks_;
  std::vector<std::size_t> chunk_len_;
};

/// The structures, by the lecture's names.
enum class NeighbourStructure : std::uint8_t { HashedGrid, KdTree, Octree };
[[nodiscard]] std::string_view to_string(NeighbourStructure s) noexcept;
/// "grid" (or "hashed-grid"), "kdtree", "octree".
[[nodiscard]] bool structure_from_string(std::string_view name, NeighbourStructure& s) noexcept;

/// One interface over the three structures.
class NeighbourSearch {
 public:
  virtual ~NeighbourSearch() = default;
  /// Indexes the points for searches within `radius` (> 0, metres). The columns must stay valid and
  /// unchanged until the next build. Fails, naming the point, on a coordinate that is not finite,
  /// and on a spread of points too wide for the structure (over 2^20 radii).
  virtual Status build(PointSet points, float radius, TaskSystem* tasks = nullptr) = 0;
  /// For every indexed point i, the other indexed points within the radius.
  virtual void find_all(NeighbourLists& out, TaskSystem* tasks = nullptr) const = 0;
  /// For every query point, the indexed points within the radius (finite coordinates).
  virtual void find(PointSet queries, NeighbourLists& out, TaskSystem* tasks = nullptr) const = 0;
  [[nodiscard]] virtual NeighbourStructure kind() const noexcept = 0;
};

[[nodiscard]] std::unique_ptr<NeighbourSearch> make_neighbour_search(NeighbourStructure kind);

/// The compact hashed grid (the default). Besides the searches it gives the Z-curve order of the
/// points, which the fluid applies to all its columns so that memory order follows space.
class HashedGrid final : public NeighbourSearch {
 public:
  Status build(PointSet points, float radius, TaskSystem* tasks = nullptr) override;
  void find_all(NeighbourLists& out, TaskSystem* tasks = nullptr) const override;
  void find(PointSet queries, NeighbourLists& out, TaskSystem* tasks = nullptr) const override;
  [[nodiscard]] NeighbourStructure kind() const noexcept override { return NeighbourStructure::HashedGrid; }

  /// True when the last build found the points already in Z-curve order (no sort was needed).
  [[nodiscard]] bool was_sorted() const noexcept { return sorted_input_; }
  /// The Z-curve order of the last build: z_order()[k] is the index of the k-th point along the
  /// curve (stable: points of one cell keep their order). Empty when was_sorted().
  [[nodiscard]] std::span<const std::uint32_t> z_order() const noexcept { return order_; }
  /// Occupied cells in the last build.
  [[nodiscard]] std::uint32_t cell_count() const noexcept { return static_cast<std::uint32_t>(cell_key_.size()); }

  struct Cells;  // private helpers' view of the grid

 private:
  PointSet input_{};
  bool sorted_input_ = true;
  float radius_ = 0.0F;
  double inv_cell_ = 1.0;
  std::int64_t origin_[3] = {0, 0, 0};  // cell coordinates are floor(x / cell) - origin_, in [0, 2^bits_)
  int bits_ = 1;
  std::vector<std::uint64_t> key_, key_scratch_;
  std::vector<std::uint32_t> order_, order_scratch_;
  std::vector<float> sx_, sy_, sz_;                // positions in curve order (when the input was not)
  std::vector<std::uint64_t> cell_key_;            // occupied cells in curve order
  std::vector<std::uint32_t> cell_start_;          // points of cell c: [cell_start_[c], cell_start_[c + 1])
  std::vector<std::uint64_t> table_key_;           // open-addressing hash table, key -> cell
  std::vector<std::uint32_t> table_cell_;
  std::uint64_t table_mask_ = 0;
};

/// nanoflann's k-d tree behind the common interface.
class KdTree final : public NeighbourSearch {
 public:
  KdTree();
  ~KdTree() override;
  Status build(PointSet points, float radius, TaskSystem* tasks = nullptr) override;
  void find_all(NeighbourLists& out, TaskSystem* tasks = nullptr) const override;
  void find(PointSet queries, NeighbourLists& out, TaskSystem* tasks = nullptr) const override;
  [[nodiscard]] NeighbourStructure kind() const noexcept override { return NeighbourStructure::KdTree; }
  /// Points per leaf (nanoflann's leaf_max_size).
  static constexpr std::uint32_t kLeafSize = 16;

 private:
  void search(PointSet queries, bool skip_self, NeighbourLists& out, TaskSystem* tasks) const;
  struct Index;
  std::unique_ptr<Index> index_;
  float radius_ = 0.0F;
};

/// A point octree on the Morton order of the points.
class Octree final : public NeighbourSearch {
 public:
  Status build(PointSet points, float radius, TaskSystem* tasks = nullptr) override;
  void find_all(NeighbourLists& out, TaskSystem* tasks = nullptr) const override;
  void find(PointSet queries, NeighbourLists& out, TaskSystem* tasks = nullptr) const override;
  [[nodiscard]] NeighbourStructure kind() const noexcept override { return NeighbourStructure::Octree; }
  /// A node is split while it holds more points than this (and is above the 10th level).
  static constexpr std::uint32_t kLeafSize = 24;

  struct Node {
    float lo[3], hi[3];          // tight bounds of the node's points
    std::uint32_t first, end;    // its points: sorted positions [first, end)
    std::uint32_t child = 0;     // first child node (children are consecutive), 0 for a leaf
    std::uint32_t children = 0;  // how many (1 .. 8)
  };

 private:
  void build_node(std::uint32_t index, std::uint32_t first, std::uint32_t end, int level);
  float radius_ = 0.0F;
  std::vector<std::uint64_t> key_, key_scratch_;
  std::vector<std::uint32_t> order_, order_scratch_;
  std::vector<float> sx_, sy_, sz_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> leaves_;
};

/// Every pair tested: the reference the structures are checked against (O(n^2), for tests).
void brute_force_neighbours(PointSet points, float radius, NeighbourLists& out);
/// Every query against every point.
void brute_force_neighbours(PointSet points, PointSet queries, float radius, NeighbourLists& out);

}  // namespace kinema::sph
