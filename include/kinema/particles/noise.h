// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Gradient noise and curl noise for turbulence. Curl noise (Bridson, Hourihan and Nordenstam 2007,
// "Curl-Noise for Procedural Fluid Flow") is the curl of a vector potential of three noise fields, so
// the flow is divergence-free: it stirs particles without bunching them into sinks or spreading them
// from sources, as real air does.
#include "kinema/particles/integrate.h"

namespace kinema::particles {

/// Gradient noise (Perlin 2002: quintic fade, gradients on the 12 cube edges, here chosen by an
/// integer hash instead of a permutation table) at p, in about [-1, 1], with its exact gradient.
float gradient_noise(float x, float y, float z, float gradient[3]) noexcept;

/// The curl of the potential (n(p), n(p + o1), n(p + o2)) at p, for two fixed offsets o1, o2; its
/// divergence is zero. Components are about -3 to 3.
Vec3f curl_noise(float x, float y, float z) noexcept;

}  // namespace kinema::particles
