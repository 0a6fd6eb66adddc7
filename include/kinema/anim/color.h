// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Colour encodings for colour tracks. Kinema's colours are linear-light sRGB primaries (three.js's
// working colour space, glTF's colour factors); sRGB-encoded values (CSS, hex codes, colour pickers)
// and OKLab (Bjorn Ottosson, 2020: a perceptual space where equal steps look equal) are converted at
// the boundary.
#include <cstdint>
#include <optional>
#include <string_view>

#include "kinema/core/math.h"

namespace kinema::anim {

/// Where a colour track interpolates. Keys and sampled values are linear RGB either way.
enum class ColorSpace : std::uint8_t {
  Linear,  ///< Linear light (the default: physically meaningful mixing).
  Srgb,    ///< The sRGB encoding (what CSS transitions do).
  Oklab,   ///< OKLab (perceptually even steps, no grey dip between complementary colours).
};

const char* to_string(ColorSpace s) noexcept;
std::optional<ColorSpace> color_space_from_string(std::string_view name) noexcept;

/// IEC 61966-2-1 transfer function: an sRGB-encoded channel in [0, 1] to linear light.
double srgb_to_linear(double c) noexcept;
/// Linear light to the sRGB encoding.
double linear_to_srgb(double c) noexcept;

/// Linear sRGB to OKLab (L in [0, 1], a and b about [-0.4, 0.4]).
Vec3 linear_srgb_to_oklab(const Vec3& rgb) noexcept;
/// OKLab to linear sRGB.
Vec3 oklab_to_linear_srgb(const Vec3& lab) noexcept;

/// A CSS hex colour "#rgb", "#rrggbb" or "#rrggbbaa" as linear RGBA (alpha stays linear).
std::optional<Vec4> color_from_hex(std::string_view hex) noexcept;

}  // namespace kinema::anim
