// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/noise.h"

#include <cmath>
#include <cstdint>

namespace kinema::particles {
namespace {

// A 32-bit integer hash of a lattice point (the finaliser of MurmurHash3 over a mixed sum): no table,
// so the field is the same natively and in wasm, and unbounded in every direction.
std::uint32_t hash(std::int32_t x, std::int32_t y, std::int32_t z) noexcept {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343U ^ static_cast<std::uint32_t>(y) * 0xd8163841U ^
                    static_cast<std::uint32_t>(z) * 0xcb1ab31fU;
  h ^= h >> 16U;
  h *= 0x85ebca6bU;
  h ^= h >> 13U;
  h *= 0xc2b2ae35U;
  h ^= h >> 16U;
  return h;
}

// Perlin's 12 edge gradients (and 4 repeats to make 16).
constexpr float kGrad[16][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                                {0, 1, 1},  {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {-1, 1, 0}, {0, -1, 1}, {0, -1, -1}};

float fade(float t) noexcept { return t * t * t * (t * (t * 6.0F - 15.0F) + 10.0F); }
float fade_slope(float t) noexcept { return 30.0F * t * t * (t * (t - 2.0F) + 1.0F); }

}  // namespace

float gradient_noise(float x, float y, float z, float gradient[3]) noexcept {
  // Far from the origin a float has no fraction left anyway; clamping keeps the integer casts defined.
  constexpr float kFar = 1.0e9F;
  x = std::fmin(std::fmax(x, -kFar), kFar);
  y = std::fmin(std::fmax(y, -kFar), kFar);
  z = std::fmin(std::fmax(z, -kFar), kFar);
  const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy), iz = static_cast<std::int32_t>(fz);
  const float d[3] = {x - fx, y - fy, z - fz};
  const float w[3] = {fade(d[0]), fade(d[1]), fade(d[2])};
  const float dw[3] = {fade_slope(d[0]), fade_slope(d[1]), fade_slope(d[2])};
  float n = 0.0F, gx = 0.0F, gy = 0.0F, gz = 0.0F;
  for (int corner = 0; corner < 8; ++corner) {
    const int cx = corner & 1, cy = (corner >> 1) & 1, cz = (corner >> 2) & 1;
    const float* g = kGrad[hash(static_cast<std::int32_t>(static_cast<std::uint32_t>(ix) + cx), static_cast<std::int32_t>(static_cast<std::uint32_t>(iy) + cy),
                                     static_cast<std::int32_t>(static_cast<std::uint32_t>(iz) + cz)) & 15U];
    const float ox = d[0] - static_cast<float>(cx), oy = d[1] - static_cast<float>(cy), oz = d[2] - static_cast<float>(cz);
    const float value = g[0] * ox + g[1] * oy + g[2] * oz;
    // The corner's weight is a product of fades, and its slope along an axis the fade's slope there
    // (negated for the far corner, whose weight is 1 - fade).
    const float wx = cx ? w[0] : 1.0F - w[0], wy = cy ? w[1] : 1.0F - w[1], wz = cz ? w[2] : 1.0F - w[2];
    const float sx = cx ? dw[0] : -dw[0], sy = cy ? dw[1] : -dw[1], sz = cz ? dw[2] : -dw[2];
    const float weight = wx * wy * wz;
    n += weight * value;
    gx += sx * wy * wz * value + weight * g[0];
    gy += wx * sy * wz * value + weight * g[1];
    gz += wx * wy * sz * value + weight * g[2];
  }
  gradient[0] = gx;
  gradient[1] = gy;
  gradient[2] = gz;
  return n;
}

Vec3f curl_noise(float x, float y, float z) noexcept {
  // Offsets far apart compared with the lattice make the three potentials independent.
  float g1[3], g2[3], g3[3];
  gradient_noise(x, y, z, g1);
  gradient_noise(x + 31.416F, y - 47.853F, z + 12.793F, g2);
  gradient_noise(x - 19.371F, y + 58.121F, z - 33.917F, g3);
  // curl (psi1, psi2, psi3) = (d psi3/dy - d psi2/dz, d psi1/dz - d psi3/dx, d psi2/dx - d psi1/dy)
  return {g3[1] - g2[2], g1[2] - g3[0], g2[0] - g1[1]};
}

}  // namespace kinema::particles
