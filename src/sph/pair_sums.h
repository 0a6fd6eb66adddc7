// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The sums over a particle's neighbour pairs that DFSPH's solves repeat a few dozen times a step.
// Each pair's kernel gradient is stored as three float columns (gx, gy, gz: the pairs of particle i
// from its start on) and the neighbours' values are gathered by index. The pairs go four at a time
// in vector lanes (GCC and clang vector extensions: SSE natively, SIMD128 in wasm), lane k taking
// pairs k, k + 4, ..., and the lanes are added last as (0 + 2) + (1 + 3); every operation is the same
// natively and in wasm (no contraction to fused multiply-adds), so both give the same bits. On the
// studio's dam break this is 1.18x per step natively and 1.45x in wasm against adding the pairs one at a
// time (docs/benchmarks.md).
#include <cstddef>
#include <cstdint>

namespace kinema::sph::detail {

using f4 = float __attribute__((vector_size(16)));
inline f4 load4(const float* p) {
  f4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline float lanes_sum(f4 v) { return (v[0] + v[2]) + (v[1] + v[3]); }

/// Pairs a particle's gradient columns hold: its c pairs, rounded up to the lanes. The slots past c
/// hold zero gradients, and the index list may be read past its end there (NeighbourLists::kSlack),
/// so the sums below need no tail loop: a zero gradient adds exactly 0 to its lane.
inline std::size_t padded_pairs(std::size_t c) { return (c + 3U) & ~std::size_t{3}; }

/// sum_q (xi + x[j_q]) (gx_q, gy_q, gz_q) over the c pairs (the gradients padded as above).
inline void gather_sum_scale(const std::uint32_t* j, const float* gx, const float* gy, const float* gz, std::size_t c, const float* x,
                             float xi, float& sx, float& sy, float& sz) {
  f4 tx = {0, 0, 0, 0}, ty = tx, tz = tx;
  const std::size_t end = padded_pairs(c);
  for (std::size_t q = 0; q < end; q += 4) {
    const f4 xj = f4{x[j[q]], x[j[q + 1]], x[j[q + 2]], x[j[q + 3]]} + xi;
    tx += xj * load4(gx + q);
    ty += xj * load4(gy + q);
    tz += xj * load4(gz + q);
  }
  sx = lanes_sum(tx);
  sy = lanes_sum(ty);
  sz = lanes_sum(tz);
}

/// sum_q (u_i - u_j) . g_q over the c pairs (padded as above), u by components: the difference first,
/// so a uniform field gives exactly 0.
inline float gather_difference_dot(const std::uint32_t* j, const float* gx, const float* gy, const float* gz, std::size_t c,
                                   const float* ux, const float* uy, const float* uz, float uix, float uiy, float uiz) {
  f4 t = {0, 0, 0, 0};
  const std::size_t end = padded_pairs(c);
  for (std::size_t q = 0; q < end; q += 4) {
    const std::uint32_t j0 = j[q], j1 = j[q + 1], j2 = j[q + 2], j3 = j[q + 3];
    const f4 dx = uix - f4{ux[j0], ux[j1], ux[j2], ux[j3]};
    const f4 dy = uiy - f4{uy[j0], uy[j1], uy[j2], uy[j3]};
    const f4 dz = uiz - f4{uz[j0], uz[j1], uz[j2], uz[j3]};
    t += dx * load4(gx + q) + dy * load4(gy + q) + dz * load4(gz + q);
  }
  return lanes_sum(t);
}

}  // namespace kinema::sph::detail
