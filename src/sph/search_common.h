// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// What the three neighbour structures share: Morton codes, the candidate buffer with its distance test, and chunked parallel loops.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "kinema/core/radix_sort.h"
#include "kinema/core/task.h"
#include "kinema/sph/neighbours.h"

namespace kinema::sph::detail {

/// Spreads the low 21 bits of a so that bit k lands on bit 3k.
inline std::uint64_t spread3(std::uint64_t a) noexcept {
  a &= 0x1fffffULL;
  a = (a | a << 32U) & 0x1f00000000ffffULL;
  a = (a | a << 16U) & 0x1f0000ff0000ffULL;
  a = (a | a << 8U) & 0x100f00f00f00f00fULL;
  a = (a | a << 4U) & 0x10c30c30c30c30c3ULL;
  a = (a | a << 2U) & 0x1249249249249249ULL;
  return a;
}
/// The inverse of spread3.
inline std::uint32_t compact3(std::uint64_t a) noexcept {
  a &= 0x1249249249249249ULL;
  a = (a ^ (a >> 2U)) & 0x10c30c30c30c30c3ULL;
  a = (a ^ (a >> 4U)) & 0x100f00f00f00f00fULL;
  a = (a ^ (a >> 8U)) & 0x1f0000ff0000ffULL;
  a = (a ^ (a >> 16U)) & 0x1f00000000ffffULL;
  a = (a ^ (a >> 32U)) & 0x1fffffULL;
  return static_cast<std::uint32_t>(a);
}
inline std::uint64_t morton3(std::uint32_t x, std::uint32_t y, std::uint32_t z) noexcept {
  return spread3(x) | (spread3(y) << 1U) | (spread3(z) << 2U);
}

/// Runs fn(chunk, begin, end) over [0, count) in chunks of `grain`, on the task system when there is
/// one. Chunk c covers [c * grain, min(count, (c + 1) * grain)).
template <class Fn>
void for_chunks(TaskSystem* tasks, std::size_t count, std::size_t grain, const Fn& fn) {
  if (count == 0) return;
  if (tasks == nullptr || tasks->thread_count() == 1) {
    for (std::size_t begin = 0, c = 0; begin < count; begin += grain, ++c) fn(c, begin, std::min(count, begin + grain));
    return;
  }
  tasks->parallel_for(count, grain, [&](std::size_t begin, std::size_t end) { fn(begin / grain, begin, end); });
}

/// Points that may be neighbours of a query, gathered from cells or leaves as coordinate columns
/// padded with points at infinity to a multiple of kPad, so the distance loop needs no tail.
struct Candidates {
  static constexpr std::uint32_t kPad = 16;
  std::vector<float> x, y, z;
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> hit;
  std::uint32_t n = 0;

  void clear() noexcept { n = 0; }
  void append(const float* px, const float* py, const float* pz, const std::uint32_t* ids, std::uint32_t first,
              std::uint32_t end) {
    const std::uint32_t m = end - first;
    reserve(n + m);
    std::memcpy(x.data() + n, px + first, m * sizeof(float));
    std::memcpy(y.data() + n, py + first, m * sizeof(float));
    std::memcpy(z.data() + n, pz + first, m * sizeof(float));
    if (ids != nullptr) {
      std::memcpy(id.data() + n, ids + first, m * sizeof(std::uint32_t));
    } else {
      for (std::uint32_t k = 0; k < m; ++k) id[n + k] = first + k;
    }
    n += m;
  }
  /// Pads the tail; call once after the last append.
  void finish() {
    const std::uint32_t padded = (n + kPad - 1) / kPad * kPad;
    reserve(padded);
    for (std::uint32_t k = n; k < padded; ++k) {
      x[k] = y[k] = z[k] = std::numeric_limits<float>::infinity();
      id[k] = 0;
    }
  }
  void reserve(std::uint32_t m) {
    const std::uint32_t want = (m + kPad - 1) / kPad * kPad;
    if (x.size() < want) {
      const std::size_t grow = std::max<std::size_t>(want, x.size() * 2);
      x.resize(grow);
      y.resize(grow);
      z.resize(grow);
      id.resize(grow);
      hit.resize(grow);
    }
  }
};

/// A chunk's output buffer: neighbour indices appended at `len`.
struct ChunkOut {
  std::vector<std::uint32_t>& buf;
  std::size_t len = 0;
  void ensure(std::size_t more) {
    if (buf.size() < len + more) buf.resize(std::max(len + more, buf.size() * 2 + 1024));
  }
};

/// One chunk's part of the answer: its own buffer, and per query where its list starts.
struct ChunkWriter {
  NeighbourLists& lists;
  std::uint32_t chunk;
  ChunkOut out;
  ChunkWriter(NeighbourLists& l, std::size_t c) : lists(l), chunk(static_cast<std::uint32_t>(c)), out{l.chunks_[c]} {}
  /// Opens query i's list (empty) at the end of the chunk's buffer.
  void start(std::uint32_t i) {
    lists.begin_[i] = static_cast<std::uint32_t>(out.len);
    lists.chunk_of_[i] = chunk;
    lists.count_[i] = 0;
  }
  void set_count(std::uint32_t i, std::uint32_t n) { lists.count_[i] = n; }
};

/// Fills `out` with the lists of `queries` queries: fn(begin, end, writer) handles the items
/// [begin, end) of one chunk (items are queries, cells or leaves, `grain` to a chunk), opening each
/// query's list with writer.start before appending to writer.out. The chunks are then joined.
template <class Fn>
void answer(NeighbourLists& out, TaskSystem* tasks, std::uint32_t queries, std::size_t items, std::size_t grain, const Fn& fn) {
  out.reset(queries, (items + grain - 1) / grain);
  for_chunks(tasks, items, grain, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    ChunkWriter w(out, chunk);
    fn(begin, end, w);
    out.chunk_len_[chunk] = w.out.len;
  });
  out.join(tasks);
}

/// Appends the ids of the candidates within sqrt(r2) of q (strictly), except `self`; returns how many.
std::uint32_t collect(Candidates& c, float qx, float qy, float qz, float r2, std::uint32_t self, ChunkOut& out);

/// Checks that every coordinate is finite; returns the first index that is not, or count.
std::uint32_t first_non_finite(PointSet p) noexcept;

}  // namespace kinema::sph::detail
