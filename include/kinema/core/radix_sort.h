// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A stable least-significant-digit radix sort of unsigned keys carrying 32-bit indices: the
// particles' depth order and the neighbour search's Z curve both sort this way.
#include <array>
#include <cstdint>
#include <vector>

namespace kinema {

/// Sorts key[0..n) ascending over their low `bits` bits, moving order[] along (stable: equal keys
/// keep their order), in passes of 11 bits. The scratch vectors are resized as needed and hold
/// nothing afterwards; reused between calls they allocate nothing once large enough.
template <class Key>
void radix_sort(std::vector<Key>& key, std::vector<std::uint32_t>& order, int bits, std::vector<Key>& key_scratch,
                std::vector<std::uint32_t>& order_scratch) {
  constexpr int kDigit = 11;
  constexpr std::uint32_t kBuckets = 1U << kDigit;
  const std::size_t n = key.size();
  key_scratch.resize(n);
  order_scratch.resize(n);
  std::array<std::uint32_t, kBuckets> count{};
  for (int shift = 0; shift < bits; shift += kDigit) {
    count.fill(0);
    for (std::size_t i = 0; i < n; ++i) ++count[(key[i] >> static_cast<unsigned>(shift)) & (kBuckets - 1)];
    std::uint32_t sum = 0;
    for (auto& c : count) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t slot = count[(key[i] >> static_cast<unsigned>(shift)) & (kBuckets - 1)]++;
      key_scratch[slot] = key[i];
      order_scratch[slot] = order[i];
    }
    key.swap(key_scratch);
    order.swap(order_scratch);
  }
}

}  // namespace kinema
