// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Particles to a surface. The lattice is cut into blocks of 8^3 nodes; only the blocks within R of a
// particle are sampled, each by gathering the particles of the blocks around it (the particles are
// sorted by the block they sit in), so no two threads write one node and the sums run in the same
// order on any thread count. The blocks are sampled and meshed a layer at a time, so the field's
// memory grows with the liquid's cross-section, not with its volume or its box.
#include "kinema/surface/particle_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "block_mesher.h"
#include "kinema/core/assert.h"
#include "kinema/core/radix_sort.h"
#include "kinema/core/task.h"
#include "kinema/sph/kernels.h"
#include "kinema/sph/neighbours.h"
#include "particles/vectorise.h"

namespace kinema::surface {

std::string_view to_string(FieldKind k) noexcept {
  return k == FieldKind::ColourField ? "colour" : k == FieldKind::AnisotropicYuTurk2013 ? "anisotropic" : "zhu-bridson";
}

bool field_kind_from_string(std::string_view name, FieldKind& k) noexcept {
  if (name == "zhu-bridson") {
    k = FieldKind::ZhuBridson2005;
  } else if (name == "colour" || name == "color") {
    k = FieldKind::ColourField;
  } else if (name == "anisotropic") {
    k = FieldKind::AnisotropicYuTurk2013;
  } else {
    return false;
  }
  return true;
}

namespace {

using detail::kBlock;
constexpr int kBlockNodes = kBlock * kBlock * kBlock;
constexpr int kKeyBits = 18;  // per axis: 2^18 blocks of 8 nodes
constexpr std::uint64_t kKeyMask = (1ULL << kKeyBits) - 1;

std::uint64_t block_key(glm::ivec3 b) {
  return static_cast<std::uint64_t>(b.x) | (static_cast<std::uint64_t>(b.y) << kKeyBits) | (static_cast<std::uint64_t>(b.z) << (2 * kKeyBits));
}
glm::ivec3 key_block(std::uint64_t k) {
  return {static_cast<int>(k & kKeyMask), static_cast<int>((k >> kKeyBits) & kKeyMask), static_cast<int>(k >> (2 * kKeyBits))};
}

enum class Side : std::uint8_t { Inside, Outside, Both };

struct Block {
  std::vector<float> values;  // kBlockNodes, x fastest; empty where never sampled
  Side side = Side::Outside;
  bool sampled = false;
};

// floor and ceil for |v| < 1024 without SSE4.1's roundss (the baseline x86-64 build has none).
int floor_small(float v) { return static_cast<int>(v + 1024.0F) - 1024; }
int ceil_small(float v) { return -floor_small(-v); }

// The rows (fixed y and z) of one block (kBlock^3 nodes, x fastest) that may pass within R = reach of
// a particle at p (block-local lattice coordinates): y0 .. y1 by z0 .. z1, empty if it misses the block.
struct RowRange {
  int y0, y1, z0, z1;
};
RowRange rows_within(const glm::vec3& p, float reach) {
  RowRange r{std::max(0, ceil_small(p.y - reach)), std::min(kBlock - 1, floor_small(p.y + reach)), std::max(0, ceil_small(p.z - reach)),
             std::min(kBlock - 1, floor_small(p.z + reach))};
  if (p.x + reach < 0.0F || p.x - reach > static_cast<float>(kBlock - 1)) r.y1 = r.y0 - 1;
  return r;
}

// Each row is summed whole, its kBlock nodes in vector lanes (GCC's and clang's vector extensions),
// the weight clamped to 0 beyond R (cutting each row to the ball's chord took a square root and two
// roundings a row and stayed scalar). Zero weights add +0 or -0: the same sums, bit for bit.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"  // 32-byte vectors by value: these helpers inline, no ABI is crossed
#endif
using Lanes = float __attribute__((vector_size(kBlock * sizeof(float))));
constexpr Lanes kLaneX = {0.0F, 1.0F, 2.0F, 3.0F, 4.0F, 5.0F, 6.0F, 7.0F};
inline Lanes load(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, const Lanes& v) { std::memcpy(p, &v, sizeof v); }

// The cubic spline's shape at q = |d| / support (q >= 0, clamped here to 1): its two pieces, both
// computed and one picked (sph::CubicSpline::w_r2's, without its branches); times w_coef, the kernel.
// Always inlined: a 32-byte vector by value must not cross between an AVX2 clone and baseline code.
[[gnu::always_inline]] inline Lanes cubic_spline_shape(Lanes q) {
  q = q < 1.0F ? q : 1.0F;
  const Lanes d = 1.0F - q, near = 6.0F * q * q * q - 6.0F * q * q + 1.0F, far = 2.0F * d * d * d;
  return q <= 0.5F ? near : far;
}

KINEMA_WIDE_CLONES KINEMA_SELECTS_VECTORISE void splat_zhu_bridson(const glm::vec3& p, float reach, float r2, float inv_r2,
                                                                   float* __restrict sw, float* __restrict sx,
                                                                   float* __restrict sy, float* __restrict sz) {
  const RowRange rr = rows_within(p, reach);
  const float px = p.x, py = p.y, pz = p.z;
  for (int z = rr.z0; z <= rr.z1; ++z) {
    const float dz = static_cast<float>(z) - pz;
    for (int y = rr.y0; y <= rr.y1; ++y) {
      const float dy = static_cast<float>(y) - py, dyz = dy * dy + dz * dz;
      if (!(dyz < r2)) continue;
      float* const w_row = sw + kBlock * (y + kBlock * z);
      float* const x_row = sx + kBlock * (y + kBlock * z);
      float* const y_row = sy + kBlock * (y + kBlock * z);
      float* const z_row = sz + kBlock * (y + kBlock * z);
      const Lanes dx = kLaneX - px, u = 1.0F - (dx * dx + dyz) * inv_r2, t = u > 0.0F ? u : 0.0F, w = t * t * t;
      store(w_row, load(w_row) + w);
      store(x_row, load(x_row) + w * px);
      store(y_row, load(y_row) + w * py);
      store(z_row, load(z_row) + w * pz);
    }
  }
}

KINEMA_WIDE_CLONES KINEMA_SELECTS_VECTORISE void splat_colour(const glm::vec3& p, float reach, float r2, const sph::CubicSpline& kernel,
                                                              float volume, float* __restrict sw) {
  const float inv_h = kernel.inv_h, coef = volume * kernel.w_coef;
  const RowRange rr = rows_within(p, reach);
  for (int z = rr.z0; z <= rr.z1; ++z) {
    const float dz = static_cast<float>(z) - p.z;
    for (int y = rr.y0; y <= rr.y1; ++y) {
      const float dy = static_cast<float>(y) - p.y, dyz = dy * dy + dz * dz;
      if (!(dyz < r2)) continue;
      float* const w_row = sw + kBlock * (y + kBlock * z);
      const Lanes dx = kLaneX - p.x, q0 = dx * dx + dyz;
      Lanes q;
      for (int x = 0; x < kBlock; ++x) q[x] = __builtin_sqrtf(q0[x]);  // (no vector square root in GCC's extensions)
      q *= inv_h;
      store(w_row, load(w_row) + coef * cubic_spline_shape(q));
    }
  }
}

// The eigenvalues (descending) and unit eigenvectors (columns) of a symmetric 3x3 matrix, by cyclic
// Jacobi rotations (converged to double precision in a few sweeps for 3x3).
void symmetric_eigen(glm::dmat3 a, glm::dvec3& values, glm::dmat3& vectors) {
  glm::dmat3 v(1.0);
  for (int sweep = 0; sweep < 16; ++sweep) {
    const double off = a[1][0] * a[1][0] + a[2][0] * a[2][0] + a[2][1] * a[2][1];
    if (off < 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]) + 1e-300) break;
    for (const auto& [p, q] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
      if (a[q][p] == 0.0) continue;
      const double theta = (a[q][q] - a[p][p]) / (2.0 * a[q][p]);
      const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
      const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
      glm::dmat3 rot(1.0);
      rot[p][p] = c;
      rot[q][q] = c;
      rot[q][p] = s;   // column q, row p
      rot[p][q] = -s;  // column p, row q
      a = glm::transpose(rot) * a * rot;
      v = v * rot;
    }
  }
  std::array<int, 3> idx{0, 1, 2};
  std::sort(idx.begin(), idx.end(), [&](int i, int j) { return a[i][i] > a[j][j]; });
  for (int k = 0; k < 3; ++k) {
    values[k] = a[idx[static_cast<std::size_t>(k)]][idx[static_cast<std::size_t>(k)]];
    vectors[k] = v[idx[static_cast<std::size_t>(k)]];
  }
}

// The cube root of p > 0 by Newton's iteration from a power of two (frexp and ldexp are exact):
// only correctly rounded operations, so natively and in wasm the same bits (the C libraries' cbrt
// differ in the last place).
double cube_root(double p) {
  int e = 0;
  (void)std::frexp(p, &e);  // p = m 2^e, m in [0.5, 1)
  const int k = e >= 0 ? e / 3 : -((-e + 2) / 3);
  double y = std::ldexp(1.0, k);  // within a factor of 2 of the root
  for (int it = 0; it < 40; ++it) {
    const double next = y - (y * y * y - p) / (3.0 * y * y);
    if (next == y) break;
    y = next;
  }
  return y;
}

// The weighted moments of a particle's neighbours, offsets d from it, weights w = 1 - (|d| / 2R)^3:
// sum w, sum w d (3), sum w d d^T (6: xx xy xz yy yz zz). Eight neighbours at a time in vector lanes,
// the lanes summed in a fixed order at the end (the same sums on any thread count).
struct NeighbourMoments {
  float m[10];
};
KINEMA_WIDE_CLONES NeighbourMoments neighbour_moments(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                                                      const std::uint32_t* __restrict ids, std::uint32_t count, float xi, float yi, float zi,
                                                      float inv_reach) {
  Lanes acc[10] = {};
  for (std::uint32_t k0 = 0; k0 < count; k0 += kBlock) {
    Lanes dx, dy, dz, live;
    for (int l = 0; l < kBlock; ++l) {
      const std::uint32_t k = k0 + static_cast<std::uint32_t>(l);
      const bool in = k < count;
      const std::uint32_t j = in ? ids[k] : ids[0];
      dx[l] = x[j] - xi;
      dy[l] = y[j] - yi;
      dz[l] = z[j] - zi;
      live[l] = in ? 1.0F : 0.0F;
    }
    const Lanes d2 = dx * dx + dy * dy + dz * dz;
    Lanes t;
    for (int l = 0; l < kBlock; ++l) t[l] = __builtin_sqrtf(d2[l]);
    t *= inv_reach;
    const Lanes w = live * (1.0F - t * t * t), wx = w * dx, wy = w * dy, wz = w * dz;
    acc[0] += w;
    acc[1] += wx;
    acc[2] += wy;
    acc[3] += wz;
    acc[4] += wx * dx;
    acc[5] += wx * dy;
    acc[6] += wx * dz;
    acc[7] += wy * dy;
    acc[8] += wy * dz;
    acc[9] += wz * dz;
  }
  NeighbourMoments out{};
  for (int m = 0; m < 10; ++m) {
    float sum = 0.0F;
    for (int l = 0; l < kBlock; ++l) sum += acc[m][l];
    out.m[m] = sum;
  }
  return out;
}

// Yu and Turk's kernels: per particle its moved centre, the symmetric matrix G (world units) that maps
// an offset into the kernel's unit ball, det G, and the kernel's half extents along x, y and z.
struct Anisotropy {
  std::vector<float> cx, cy, cz;
  std::vector<glm::mat3> g;
  std::vector<float> det;
  std::vector<float> coef;  // V det(G) w_coef in lattice units: each splat's factor (particle_surface fills it)
  std::vector<glm::vec3> extent;
  float max_extent = 0.0F;
};

// Per particle, from its neighbours within 2R (Yu and Turk's r_i = 2h, h their kernel's support R):
// weights w = 1 - (d / 2R)^3, the weighted mean and covariance C = F diag(s1 >= s2 >= s3) F^T;
// s2 and s3 raised to s1 / kr (kr = 4), the kernel G = F diag(1 / a_k) F^T with semi-axes
// a_k = R s_k / cbrt(s1 s2 s3), so that det G = 1 / R^3 as for the isotropic kernel (the
// normalisation of Yu and Turk's k_s, here per particle: a flat neighbourhood's kernel widens along
// the surface as much as it thins across it); under kMinNeighbours neighbours a ball of R / 2 (k_n).
// The centre moves `smoothing` (lambda) of the way to the weighted mean. Neighbours are found for
// chunks of particles along the grid's Z-curve, each chunk's lists on their own (memory per chunk).
bool yu_turk(std::span<const float> x, std::span<const float> y, std::span<const float> z, float radius, float smoothing,
             TaskSystem& ts, Anisotropy& a) {
  constexpr std::uint32_t kMinNeighbours = 25;  // N_eps, counting the particle itself
  constexpr double kStretch = 4.0, kIsolated = 0.5;
  constexpr std::uint32_t kChunk = 1024;
  const auto n = static_cast<std::uint32_t>(x.size());
  const float reach = 2.0F * radius, inv_reach = 1.0F / reach;
  sph::HashedGrid grid;
  if (!grid.build(sph::PointSet{x.data(), y.data(), z.data(), n}, reach, &ts)) return false;  // (coordinates are checked)
  const auto curve = grid.z_order();
  a.cx.resize(n);
  a.cy.resize(n);
  a.cz.resize(n);
  a.g.resize(n);
  a.det.resize(n);
  a.extent.resize(n);
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  ts.parallel_for(chunks, 1, [&](std::size_t c0, std::size_t c1) {
    std::vector<float> qx, qy, qz;
    std::vector<std::uint32_t> ids;
    sph::NeighbourLists lists;
    for (std::size_t c = c0; c < c1; ++c) {
      const std::size_t begin = c * kChunk, end = std::min<std::size_t>(n, begin + kChunk);
      ids.clear();
      qx.clear();
      qy.clear();
      qz.clear();
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t i = curve.empty() ? static_cast<std::uint32_t>(k) : curve[k];
        ids.push_back(i);
        qx.push_back(x[i]);
        qy.push_back(y[i]);
        qz.push_back(z[i]);
      }
      grid.find(sph::PointSet{qx.data(), qy.data(), qz.data(), static_cast<std::uint32_t>(ids.size())}, lists);
      for (std::uint32_t q = 0; q < ids.size(); ++q) {
        const std::uint32_t i = ids[q];
        const float xi = x[i], yi = y[i], zi = z[i];
        const auto around = lists.of(q);  // the particle itself among them
        const NeighbourMoments mo = neighbour_moments(x.data(), y.data(), z.data(), around.data(), static_cast<std::uint32_t>(around.size()),
                                                      xi, yi, zi, inv_reach);
        const float sw = mo.m[0], sx = mo.m[1], sy = mo.m[2], sz = mo.m[3], sxx = mo.m[4], sxy = mo.m[5], sxz = mo.m[6], syy = mo.m[7],
                    syz = mo.m[8], szz = mo.m[9];
        const glm::dvec3 mean_offset = glm::dvec3(sx, sy, sz) / static_cast<double>(sw);
        const glm::dvec3 centre = glm::dvec3(xi, yi, zi) + static_cast<double>(smoothing) * mean_offset;
        a.cx[i] = static_cast<float>(centre.x);
        a.cy[i] = static_cast<float>(centre.y);
        a.cz[i] = static_cast<float>(centre.z);
        glm::dvec3 axes(kIsolated * radius);
        glm::dmat3 frame(1.0);
        if (around.size() >= kMinNeighbours) {
          // C = sum w (d - m)(d - m)^T / sum w = sum w d d^T / sum w - m m^T.
          const glm::dmat3 second(glm::dvec3(sxx, sxy, sxz), glm::dvec3(sxy, syy, syz), glm::dvec3(sxz, syz, szz));
          const glm::dmat3 cov = second / static_cast<double>(sw) - glm::outerProduct(mean_offset, mean_offset);
          glm::dvec3 values;
          symmetric_eigen(cov, values, frame);
          if (values[0] > 0.0) {
            const glm::dvec3 sig(values[0], std::max(values[1], values[0] / kStretch), std::max(values[2], values[0] / kStretch));
            axes = static_cast<double>(radius) * sig / cube_root(sig.x * sig.y * sig.z);
          }
        }
        const glm::dmat3 g = frame * glm::dmat3(glm::dvec3(1.0 / axes.x, 0, 0), glm::dvec3(0, 1.0 / axes.y, 0), glm::dvec3(0, 0, 1.0 / axes.z)) *
                             glm::transpose(frame);
        a.g[i] = glm::mat3(g);
        a.det[i] = static_cast<float>(1.0 / (axes.x * axes.y * axes.z));
        // The ellipsoid {d : |G d| <= 1} reaches sqrt((G^-2)_kk) along axis k: G^-1 = F diag(a) F^T.
        const glm::dmat3 inv = frame * glm::dmat3(glm::dvec3(axes.x, 0, 0), glm::dvec3(0, axes.y, 0), glm::dvec3(0, 0, axes.z)) * glm::transpose(frame);
        a.extent[i] = glm::vec3(glm::length(inv[0]), glm::length(inv[1]), glm::length(inv[2]));
      }
    }
  });
  for (const glm::vec3& e : a.extent) a.max_extent = std::max({a.max_extent, e.x, e.y, e.z});
  return true;
}

// One particle's anisotropic kernel into a block's colour sums: g and the half extents e in lattice
// units, p the centre (block-local lattice coordinates), coef its V det(G) w_coef; the ellipsoid's
// bounding box, rows in vector lanes.
KINEMA_WIDE_CLONES KINEMA_SELECTS_VECTORISE void splat_anisotropic(const glm::vec3& p, const glm::mat3& g, float coef, const glm::vec3& e,
                                                                   float* __restrict sw) {
  const int z0 = std::max(0, ceil_small(p.z - e.z)), z1 = std::min(kBlock - 1, floor_small(p.z + e.z));
  const int y0 = std::max(0, ceil_small(p.y - e.y)), y1 = std::min(kBlock - 1, floor_small(p.y + e.y));
  if (z0 > z1 || y0 > y1 || p.x + e.x < 0.0F || p.x - e.x > static_cast<float>(kBlock - 1)) return;
  const Lanes dx = kLaneX - p.x;
  const Lanes ax = g[0][0] * dx, ay = g[0][1] * dx, az = g[0][2] * dx;  // G's first column times dx
  for (int z = z0; z <= z1; ++z) {
    const float dz = static_cast<float>(z) - p.z;
    for (int y = y0; y <= y1; ++y) {
      const float dy = static_cast<float>(y) - p.y;
      const float bx = g[1][0] * dy + g[2][0] * dz, by = g[1][1] * dy + g[2][1] * dz, bz = g[1][2] * dy + g[2][2] * dz;
      const Lanes gx = ax + bx, gy = ay + by, gz = az + bz, q2 = gx * gx + gy * gy + gz * gz;
      Lanes q;
      for (int k = 0; k < kBlock; ++k) q[k] = __builtin_sqrtf(q2[k]);
      float* const w_row = sw + kBlock * (y + kBlock * z);
      store(w_row, load(w_row) + coef * cubic_spline_shape(q));
    }
  }
}

}  // namespace

Result<SurfaceMesh> particle_surface(std::span<const float> x, std::span<const float> y, std::span<const float> z,
                                     const ParticleSurfaceDesc& desc, TaskSystem* tasks, ParticleSurfaceStats* stats) {
  const float r = desc.particle_radius;
  if (!(r > 0.0F) || !std::isfinite(r)) return fail("particle surface: particle_radius must be positive");
  const float voxel = desc.voxel > 0.0F ? desc.voxel : r;
  const float radius = desc.kernel_radius > 0.0F ? desc.kernel_radius : 4.0F * r;
  if (!std::isfinite(voxel) || voxel < r / 8.0F) return fail("particle surface: voxel must be at least particle_radius / 8");
  if (!std::isfinite(radius) || !(radius > r) || radius > 64.0F * voxel) {
    return fail("particle surface: kernel_radius must be above particle_radius and at most 64 voxels");
  }
  if (desc.field != FieldKind::ZhuBridson2005 && !(desc.iso > 0.0F && desc.iso < 1.0F)) return fail("particle surface: iso must be in (0, 1)");
  if (!(desc.anisotropic_smoothing >= 0.0F && desc.anisotropic_smoothing <= 1.0F)) {
    return fail("particle surface: anisotropic_smoothing must be in [0, 1]");
  }
  if (desc.smoothing_iterations < 0 || desc.smoothing_iterations > 100) return fail("particle surface: smoothing_iterations must be 0 .. 100");
  if (x.size() != y.size() || x.size() != z.size()) return fail("particle surface: x, y and z differ in length");
  const std::size_t n = x.size();
  SurfaceMesh empty;
  if (stats != nullptr) *stats = {};
  if (n == 0) return empty;
  if (n > 0xFFFFFFFFU) return fail("particle surface: over 2^32 particles");
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 p(x[i], y[i], z[i]);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || glm::any(glm::greaterThan(glm::abs(p), glm::vec3(1.0e9F)))) {
      return fail("particle surface: particle " + std::to_string(i) + " has a coordinate that is not finite or beyond 1e9 m");
    }
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  TaskSystem inline_tasks(1);
  TaskSystem& ts = tasks != nullptr ? *tasks : inline_tasks;
  // Yu and Turk's kernels, and their moved centres in place of the particles (weighted means of
  // neighbours: inside the particles' bounding box).
  const bool anisotropic = desc.field == FieldKind::AnisotropicYuTurk2013;
  Anisotropy aniso;
  if (anisotropic) {
    if (!yu_turk(x, y, z, radius, desc.anisotropic_smoothing, ts, aniso)) {
      return fail("particle surface: the particles spread over more than 2^20 neighbourhoods (2 kernel radii) along an axis");
    }
    x = aniso.cx;
    y = aniso.cy;
    z = aniso.cz;
  }
  // How far a particle's kernel reaches: R, or the longest anisotropic kernel's extent.
  const float kernel_reach = anisotropic ? std::max(aniso.max_extent, radius) : radius;
  const int reach = static_cast<int>(std::ceil(kernel_reach / voxel));  // nodes a particle reaches, each way
  // Node (0, 0, 0) at least `reach` + 1 nodes below every particle, so that block coordinates stay >= 0.
  const glm::dvec3 origin = glm::floor(glm::dvec3(lo) / static_cast<double>(voxel)) * static_cast<double>(voxel) -
                            static_cast<double>(voxel) * (reach + kBlock);
  const glm::dvec3 extent = (glm::dvec3(hi) - origin) / static_cast<double>(voxel) + static_cast<double>(reach + kBlock);
  if (glm::any(glm::greaterThan(extent, glm::dvec3(static_cast<double>(kBlock) * static_cast<double>(1U << kKeyBits) - 1.0)))) {
    return fail("particle surface: the particles spread over more than 2^21 voxels along an axis");
  }
  (void)cube_cases();

  // Lattice coordinates (in voxels) and the block each particle sits in; particles sorted by it.
  std::vector<glm::vec3> lat(n);
  std::vector<std::uint64_t> key(n);
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    lat[i] = glm::vec3((glm::dvec3(x[i], y[i], z[i]) - origin) / static_cast<double>(voxel));
    key[i] = block_key(glm::ivec3(glm::floor(lat[i])) / kBlock);
    order[i] = static_cast<std::uint32_t>(i);
  }
  {
    std::vector<std::uint64_t> ks;
    std::vector<std::uint32_t> os;
    radix_sort(key, order, 3 * kKeyBits, ks, os);
  }
  // The occupied ("home") blocks: their particles order[start[h] .. start[h + 1]).
  std::vector<std::uint64_t> home_key;
  std::vector<std::uint32_t> home_start;
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0 || key[i] != key[i - 1]) {
      home_key.push_back(key[i]);
      home_start.push_back(static_cast<std::uint32_t>(i));
    }
  }
  home_start.push_back(static_cast<std::uint32_t>(n));
  {  // lattice coordinates in the sorted order, and each home block's bounding box
    std::vector<glm::vec3> sorted(n);
    for (std::size_t k = 0; k < n; ++k) sorted[k] = lat[order[k]];
    lat.swap(sorted);
  }
  std::vector<glm::vec3> home_lo(home_key.size(), glm::vec3(INFINITY)), home_hi(home_key.size(), glm::vec3(-INFINITY));
  for (std::size_t h = 0; h < home_key.size(); ++h) {
    for (std::uint32_t k = home_start[h]; k < home_start[h + 1]; ++k) {
      home_lo[h] = glm::min(home_lo[h], lat[k]);
      home_hi[h] = glm::max(home_hi[h], lat[k]);
    }
  }
  std::unordered_map<std::uint64_t, std::uint32_t> home_of;
  home_of.reserve(home_key.size() * 2);
  for (std::size_t h = 0; h < home_key.size(); ++h) home_of.emplace(home_key[h], static_cast<std::uint32_t>(h));

  // The blocks the particles reach (R about their home block's particles), and below each of those
  // the seven whose cells reach into it: the jobs, sorted by key.
  const int block_reach = (reach + kBlock - 1) / kBlock;
  std::vector<std::uint64_t> reached;
  for (std::size_t h = 0; h < home_key.size(); ++h) {
    const glm::vec3 plo = home_lo[h], phi = home_hi[h];
    const glm::ivec3 b0 = glm::ivec3(glm::ceil(plo - kernel_reach / voxel)) / kBlock;
    const glm::ivec3 b1 = glm::ivec3(glm::floor(phi + kernel_reach / voxel)) / kBlock;
    for (int bz = b0.z; bz <= b1.z; ++bz) {
      for (int by = b0.y; by <= b1.y; ++by) {
        for (int bx = b0.x; bx <= b1.x; ++bx) reached.push_back(block_key({bx, by, bz}));
      }
    }
    if (reached.size() > 4ULL * desc.max_blocks) {
      std::sort(reached.begin(), reached.end());
      reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
      if (reached.size() > desc.max_blocks) break;
    }
  }
  std::sort(reached.begin(), reached.end());
  reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
  if (reached.size() > desc.max_blocks) {
    return fail("particle surface: the particles reach over " + std::to_string(desc.max_blocks) +
                " lattice blocks (max_blocks); a larger voxel or fewer particles");
  }
  std::vector<std::uint64_t> jobs;
  jobs.reserve(reached.size() * 2);
  for (const std::uint64_t k : reached) {
    const glm::ivec3 b = key_block(k);
    for (int d = 0; d < 8; ++d) jobs.push_back(block_key(b - detail::corner_offset(d)));
  }
  std::sort(jobs.begin(), jobs.end());
  jobs.erase(std::unique(jobs.begin(), jobs.end()), jobs.end());
  const auto job_of = [&](glm::ivec3 b) -> std::int64_t {
    if (glm::any(glm::lessThan(b, glm::ivec3(0)))) return -1;
    const std::uint64_t k = block_key(b);
    const auto it = std::lower_bound(jobs.begin(), jobs.end(), k);
    return it != jobs.end() && *it == k ? it - jobs.begin() : -1;
  };

  // Sample the reached blocks.
  std::vector<Block> blocks(jobs.size());
  const float reach_f = radius / voxel, r2 = reach_f * reach_f, inv_r2 = 1.0F / r2, gather_f = kernel_reach / voxel;
  const sph::CubicSpline kernel(radius / voxel);
  const float volume = (2.0F * r / voxel) * (2.0F * r / voxel) * (2.0F * r / voxel);  // in voxels^3
  const bool colour = desc.field != FieldKind::ZhuBridson2005;  // a colour field, and iso - c the value
  if (anisotropic) {  // the kernels in lattice units, once, each with its factor (w_coef of support 1)
    const float unit_coef = sph::CubicSpline(1.0F).w_coef;
    aniso.coef.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      aniso.g[i] *= voxel;
      aniso.coef[i] = volume * (aniso.det[i] * voxel * voxel * voxel) * unit_coef;
      aniso.extent[i] /= voxel;
    }
  }
  const float r_lat = r / voxel, outside = colour ? desc.iso : radius / voxel;
  const auto sample = [&](std::size_t begin, std::size_t end) {
    std::vector<float> sw(kBlockNodes), sx(kBlockNodes), sy(kBlockNodes), sz(kBlockNodes);
    for (std::size_t j = begin; j < end; ++j) {
      if (!std::binary_search(reached.begin(), reached.end(), jobs[j])) continue;
      const glm::ivec3 b = key_block(jobs[j]);
      const glm::ivec3 n0 = b * kBlock;
      std::fill(sw.begin(), sw.end(), 0.0F);
      std::fill(sx.begin(), sx.end(), 0.0F);
      std::fill(sy.begin(), sy.end(), 0.0F);
      std::fill(sz.begin(), sz.end(), 0.0F);
      const glm::ivec3 h0 = glm::max(b - block_reach, glm::ivec3(0)), h1 = b + block_reach;
      for (int hz = h0.z; hz <= h1.z; ++hz) {
        for (int hy = h0.y; hy <= h1.y; ++hy) {
          for (int hx = h0.x; hx <= h1.x; ++hx) {
            const auto it = home_of.find(block_key({hx, hy, hz}));
            if (it == home_of.end()) continue;
            const std::uint32_t h = it->second;
            // The home block's particles, expanded by R, must reach this block.
            if (glm::any(glm::lessThan(home_hi[h] + gather_f, glm::vec3(n0))) ||
                glm::any(glm::greaterThan(home_lo[h] - gather_f, glm::vec3(n0 + (kBlock - 1))))) {
              continue;
            }
            for (std::uint32_t k = home_start[h]; k < home_start[h + 1]; ++k) {
              const glm::vec3 p = lat[k] - glm::vec3(n0);  // block-local lattice coordinates
              if (anisotropic) {
                const std::uint32_t i = order[k];
                splat_anisotropic(p, aniso.g[i], aniso.coef[i], aniso.extent[i], sw.data());
              } else if (colour) {
                splat_colour(p, reach_f, r2, kernel, volume, sw.data());
              } else {
                splat_zhu_bridson(p, reach_f, r2, inv_r2, sw.data(), sx.data(), sy.data(), sz.data());
              }
            }
          }
        }
      }
      Block& blk = blocks[j];
      blk.values.resize(kBlockNodes);
      blk.sampled = true;
      bool any_in = false, any_out = false;
      for (int i = 0; i < kBlockNodes; ++i) {
        const auto u = static_cast<std::size_t>(i);
        float v;
        if (colour) {
          v = desc.iso - sw[u];
        } else if (sw[u] > 0.0F) {
          const glm::vec3 node(static_cast<float>(i % kBlock), static_cast<float>((i / kBlock) % kBlock), static_cast<float>(i / (kBlock * kBlock)));
          v = glm::length(node - glm::vec3(sx[u], sy[u], sz[u]) / sw[u]) - r_lat;
        } else {
          v = outside;
        }
        blk.values[u] = v;
        any_in |= v < 0.0F;
        any_out |= !(v < 0.0F);
      }
      blk.side = any_in && any_out ? Side::Both : any_in ? Side::Inside : Side::Outside;
    }
  };

  // Mesh every job whose nodes and the layer above them are not all on one side.
  std::vector<detail::BlockMesh> meshes(jobs.size());
  std::vector<std::array<std::int64_t, 8>> above(jobs.size());
  std::vector<std::uint8_t> meshed(jobs.size(), 0);
  const auto mesh_jobs = [&](std::size_t begin, std::size_t end) {
    detail::BlockNodes nodes;
    for (std::size_t j = begin; j < end; ++j) {
      const glm::ivec3 b = key_block(jobs[j]);
      bool mixed = false;
      const Side s0 = blocks[j].side;
      for (int d = 0; d < 8; ++d) {
        above[j][static_cast<std::size_t>(d)] = job_of(b + detail::corner_offset(d));
        const std::int64_t a = above[j][static_cast<std::size_t>(d)];
        const Side s = a < 0 ? Side::Outside : blocks[static_cast<std::size_t>(a)].side;
        mixed |= s == Side::Both || s != s0;
      }
      if (!mixed) continue;
      meshed[j] = 1;
      std::array<const Block*, 27> around{};
      for (int d = 0; d < 27; ++d) {
        const std::int64_t a = job_of(b + glm::ivec3(d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1));
        around[static_cast<std::size_t>(d)] = a < 0 ? nullptr : &blocks[static_cast<std::size_t>(a)];
      }
      for (int lz = -1; lz <= kBlock + 1; ++lz) {
        const int oz = lz < 0 ? 0 : lz < kBlock ? 1 : 2, iz = lz - (oz - 1) * kBlock;
        for (int ly = -1; ly <= kBlock + 1; ++ly) {
          const int oy = ly < 0 ? 0 : ly < kBlock ? 1 : 2, iy = ly - (oy - 1) * kBlock;
          for (int lx = -1; lx <= kBlock + 1; ++lx) {
            const int ox = lx < 0 ? 0 : lx < kBlock ? 1 : 2, ix = lx - (ox - 1) * kBlock;
            const Block* nb = around[static_cast<std::size_t>(ox + 3 * (oy + 3 * oz))];
            float v = outside;
            if (nb != nullptr && nb->sampled) {
              KINEMA_ASSERT(!nb->values.empty(), "a block's values were freed before its neighbours were meshed");
              v = nb->values[static_cast<std::size_t>(ix + kBlock * (iy + kBlock * iz))];
            }
            nodes.v[static_cast<std::size_t>(detail::BlockNodes::index(lx, ly, lz))] = v;
          }
        }
      }
      const glm::dvec3 base = origin + static_cast<double>(voxel) * glm::dvec3(b * kBlock);
      detail::mesh_block(nodes, 0.0F, glm::vec3(base), voxel, meshes[j]);
    }
  };

  // In slabs, one layer of blocks (z) at a time, since the keys sort by z first: sample slab s, mesh
  // slab s - 1 (its cells reach into slab s, its rims into s - 2), free slab s - 2's values. At most
  // three slabs' values are held, so memory grows with the liquid's cross-section, not its volume.
  std::vector<std::size_t> slab_start;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (j == 0 || key_block(jobs[j]).z != key_block(jobs[j - 1]).z) slab_start.push_back(j);
  }
  slab_start.push_back(jobs.size());
  const std::size_t slabs = slab_start.size() - 1;
  std::size_t held = 0, peak = 0;
  const auto in_slab = [&](std::size_t s, const auto& fn) {
    ts.parallel_for(slab_start[s + 1] - slab_start[s], 4,
                    [&](std::size_t begin, std::size_t end) { fn(slab_start[s] + begin, slab_start[s] + end); });
  };
  for (std::size_t s = 0; s <= slabs; ++s) {
    if (s < slabs) {
      in_slab(s, sample);
      for (std::size_t j = slab_start[s]; j < slab_start[s + 1]; ++j) held += blocks[j].sampled ? 1 : 0;
      peak = std::max(peak, held);
    }
    if (s >= 1) in_slab(s - 1, mesh_jobs);
    if (s >= 2) {
      for (std::size_t j = slab_start[s - 2]; j < slab_start[s - 1]; ++j) {
        if (blocks[j].sampled) --held;
        std::vector<float>().swap(blocks[j].values);
      }
    }
  }
  if (stats != nullptr) {
    stats->blocks = static_cast<std::uint32_t>(reached.size());
    stats->peak_held_blocks = static_cast<std::uint32_t>(peak);
    stats->surface_blocks = static_cast<std::uint32_t>(std::count(meshed.begin(), meshed.end(), std::uint8_t{1}));
  }
  const auto neighbour = [&](std::size_t j, glm::ivec3 d) { return above[j][static_cast<std::size_t>(d.x | (d.y << 1) | (d.z << 2))]; };
  SurfaceMesh mesh = detail::assemble(meshes, neighbour, ts);
  taubin_smooth(mesh, desc.smoothing_iterations, 0.5F, -0.53F, &ts);
  return mesh;
}

}  // namespace kinema::surface
