// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Particles to a liquid's surface: a scalar field sampled on a lattice only in blocks near the
// particles, meshed by marching cubes (kinema/surface/marching_cubes.h).
#include <cstdint>
#include <span>
#include <string_view>

#include "kinema/core/result.h"
#include "kinema/surface/marching_cubes.h"

namespace kinema::surface {

/// Which scalar field the particles make.
enum class FieldKind : std::uint8_t {
  /// Zhu and Bridson 2005, "Animating sand as a fluid": phi(x) = |x - xbar| - r, xbar the mean of the
  /// particles within R weighted by k(s) = max(0, 1 - s^2)^3, s = |x - x_i| / R; the surface is phi = 0.
  ZhuBridson2005,
  /// The SPH colour field c(x) = sum_i V_i W(|x - x_i|, R), V_i = (2r)^3 the particles' rest volume and
  /// W the cubic spline; the surface is c = iso (half the interior's 1 by default).
  ColourField,
  /// Yu and Turk 2013, "Reconstructing surfaces of particle-based fluids using anisotropic kernels": the
  /// colour field with each particle's kernel an ellipsoid along its neighbourhood's principal axes
  /// (the covariance of the particles within 2R, weights 1 - (d / 2R)^3; semi-axes in proportion to
  /// its eigenvalues s_1 >= s_2 >= s_3, s_2 and s_3 at least s_1 / 4, scaled so that the kernel keeps
  /// the isotropic one's volume; with under 25 neighbours a ball of R / 2), and its centre moved
  /// anisotropic_smoothing of the way to the neighbours' weighted mean: flat faces and thin sheets
  /// where isotropic kernels leave a bump per particle, and drops where they leave nothing.
  AnisotropicYuTurk2013,
};
/// "zhu-bridson", "colour", "anisotropic".
[[nodiscard]] std::string_view to_string(FieldKind k) noexcept;
[[nodiscard]] bool field_kind_from_string(std::string_view name, FieldKind& k) noexcept;

/// How particles become a surface. Lengths in metres.
struct ParticleSurfaceDesc {
  float particle_radius = 0.01F;  ///< r: the particles sit 2r apart at rest; > 0.
  /// The lattice spacing; 0 picks r (two nodes per particle spacing). At least r / 8.
  float voxel = 0.0F;
  /// R, the field's kernel radius; 0 picks 4r (Zhu and Bridson's twice the particle spacing, and the
  /// fluid's default support). r .. 64 voxels.
  float kernel_radius = 0.0F;
  FieldKind field = FieldKind::ZhuBridson2005;
  /// The colour fields' level (ColourField, AnisotropicYuTurk2013), 0 .. 1 (ZhuBridson2005's is 0).
  float iso = 0.5F;
  /// At most this many lattice blocks (8^3 cells each) near the particles: a guard against an absurd
  /// spread or voxel (the default, 2^22 blocks, is 2 G nodes).
  std::uint32_t max_blocks = 1U << 22U;
  /// AnisotropicYuTurk2013's lambda: how far each kernel's centre moves to its neighbours' weighted
  /// mean, 0 .. 1. 0 (the default) keeps the liquid's volume; Yu and Turk used 0.9 to 1, which
  /// flattens further but moves every face inwards by about lambda particle spacings (a jittered
  /// block 8 particles thick: 0.5 halves its top's bumps against the colour field's and loses 20%
  /// of its volume; 0 takes 40% off the bumps and keeps the volume within 1%).
  float anisotropic_smoothing = 0.0F;
  /// Taubin smoothing steps applied to the mesh (taubin_smooth), 0 (none, the default) .. 100.
  int smoothing_iterations = 0;
};

/// What a particle surface took.
struct ParticleSurfaceStats {
  std::uint32_t blocks = 0;         ///< Blocks of the lattice that particles reach.
  std::uint32_t surface_blocks = 0; ///< Blocks whose cells the surface crosses (meshed).
  /// The most blocks whose field values were held at once (a few layers of blocks: the sweep's memory).
  std::uint32_t peak_held_blocks = 0;
};

/// The surface of the particles at (x[i], y[i], z[i]): closed, consistently oriented (normals out
/// of the liquid), welded. The field is sampled only in the lattice's blocks within R of a particle,
/// a layer of blocks at a time: memory grows with the liquid's cross-section, not with its box.
/// Fails on a bad description or a coordinate that is not finite (naming the particle), or when the
/// particles reach more than max_blocks blocks.
/// The same mesh, vertex for vertex, for any thread count.
Result<SurfaceMesh> particle_surface(std::span<const float> x, std::span<const float> y, std::span<const float> z,
                                     const ParticleSurfaceDesc& desc, TaskSystem* tasks = nullptr,
                                     ParticleSurfaceStats* stats = nullptr);

}  // namespace kinema::surface
