// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The sums over a particle's neighbour pairs that DFSPH's solves repeat a few dozen times a step.
// Each pair's kernel gradient is stored as three float columns (gx, gy, gz: the pairs of particle i
// from its start on) and the neighbours' values are gathered by index. The pairs are added in order,
// one at a time: the same bits as glm's vec3 arithmetic over an array of vec3. (Four pairs at a time
// in vector lanes is 1.4x faster but changes the rounding, and the solver's stopping point with it:
// see docs/sph.md, "Known limits".)
#include <cstddef>
#include <cstdint>

namespace kinema::sph::detail {

/// sum_q (xi + x[j_q]) (gx_q, gy_q, gz_q) over the c pairs.
inline void gather_sum_scale(const std::uint32_t* j, const float* gx, const float* gy, const float* gz, std::size_t c, const float* x,
                             float xi, float& sx, float& sy, float& sz) {
  float tx = 0.0F, ty = 0.0F, tz = 0.0F;
  for (std::size_t q = 0; q < c; ++q) {
    const float xj = xi + x[j[q]];
    tx += xj * gx[q];
    ty += xj * gy[q];
    tz += xj * gz[q];
  }
  sx = tx;
  sy = ty;
  sz = tz;
}

/// sum_q (u_i - u_j) . g_q over the c pairs, u by components: the difference first, so a uniform
/// field gives exactly 0.
inline float gather_difference_dot(const std::uint32_t* j, const float* gx, const float* gy, const float* gz, std::size_t c,
                                   const float* ux, const float* uy, const float* uz, float uix, float uiy, float uiz) {
  float t = 0.0F;
  for (std::size_t q = 0; q < c; ++q) t += (uix - ux[j[q]]) * gx[q] + (uiy - uy[j[q]]) * gy[q] + (uiz - uz[j[q]]) * gz[q];
  return t;
}

}  // namespace kinema::sph::detail
