// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/color.h"

#include <cmath>

namespace kinema::anim {

const char* to_string(ColorSpace s) noexcept {
  switch (s) {
    case ColorSpace::Linear: return "linear";
    case ColorSpace::Srgb: return "srgb";
    case ColorSpace::Oklab: return "oklab";
  }
  return "linear";
}

std::optional<ColorSpace> color_space_from_string(std::string_view name) noexcept {
  if (name == "linear") return ColorSpace::Linear;
  if (name == "srgb") return ColorSpace::Srgb;
  if (name == "oklab") return ColorSpace::Oklab;
  return std::nullopt;
}

double srgb_to_linear(double c) noexcept {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double c) noexcept {
  return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// The matrices of Ottosson's reference implementation (https://bottosson.github.io/posts/oklab/).
Vec3 linear_srgb_to_oklab(const Vec3& c) noexcept {
  const double l = 0.4122214708 * c.r + 0.5363325363 * c.g + 0.0514459929 * c.b;
  const double m = 0.2119034982 * c.r + 0.6806995451 * c.g + 0.1073969566 * c.b;
  const double s = 0.0883024619 * c.r + 0.2817188376 * c.g + 0.6299787005 * c.b;
  const double l_ = std::cbrt(l);
  const double m_ = std::cbrt(m);
  const double s_ = std::cbrt(s);
  return {0.2104542553 * l_ + 0.7936177850 * m_ - 0.0040720468 * s_,
          1.9779984951 * l_ - 2.4285922050 * m_ + 0.4505937099 * s_,
          0.0259040371 * l_ + 0.7827717662 * m_ - 0.8086757660 * s_};
}

Vec3 oklab_to_linear_srgb(const Vec3& c) noexcept {
  const double l_ = c.x + 0.3963377774 * c.y + 0.2158037573 * c.z;
  const double m_ = c.x - 0.1055613458 * c.y - 0.0638541728 * c.z;
  const double s_ = c.x - 0.0894841775 * c.y - 1.2914855480 * c.z;
  const double l = l_ * l_ * l_;
  const double m = m_ * m_ * m_;
  const double s = s_ * s_ * s_;
  return {+4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
          -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
          -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s};
}

std::optional<Vec4> color_from_hex(std::string_view hex) noexcept {
  if (hex.empty() || hex[0] != '#') return std::nullopt;
  hex.remove_prefix(1);
  auto digit = [](char ch) -> int {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return -1;
  };
  double channel[4] = {0.0, 0.0, 0.0, 1.0};
  if (hex.size() == 3) {
    for (int i = 0; i < 3; ++i) {
      const int d = digit(hex[i]);
      if (d < 0) return std::nullopt;
      channel[i] = (d * 17) / 255.0;
    }
  } else if (hex.size() == 6 || hex.size() == 8) {
    for (std::size_t i = 0; i < hex.size() / 2; ++i) {
      const int hi = digit(hex[2 * i]);
      const int lo = digit(hex[2 * i + 1]);
      if (hi < 0 || lo < 0) return std::nullopt;
      channel[i] = (hi * 16 + lo) / 255.0;
    }
  } else {
    return std::nullopt;
  }
  return Vec4(srgb_to_linear(channel[0]), srgb_to_linear(channel[1]), srgb_to_linear(channel[2]), channel[3]);
}

}  // namespace kinema::anim
