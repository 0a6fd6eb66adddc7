// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/frame_io.h"

#include "kinema/core/bytes.h"
#include "kinema/core/file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace kinema::particles {
namespace {

std::uint8_t to_srgb8(float linear) {
  const float c = std::clamp(linear, 0.0F, 1.0F);
  const float s = c <= 0.0031308F ? 12.92F * c : 1.055F * std::pow(c, 1.0F / 2.4F) - 0.055F;
  return static_cast<std::uint8_t>(std::lround(s * 255.0F));
}

}  // namespace

std::string frame_bytes(const ParticleStore& s, FrameFormat format) {
  const std::size_t n = s.size();
  const auto col = [&](Column c) { return s.column(c); };
  std::string out;
  if (format == FrameFormat::Ply) {
    out = "ply\nformat binary_little_endian 1.0\ncomment made by Kinema\nelement vertex " + std::to_string(n) +
          "\nproperty float x\nproperty float y\nproperty float z\nproperty float vx\nproperty float vy\nproperty float vz\n"
          "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\nproperty float size\nend_header\n";
    out.reserve(out.size() + n * 32);
    for (std::size_t i = 0; i < n; ++i) {
      for (Column c : {Column::PositionX, Column::PositionY, Column::PositionZ, Column::VelocityX, Column::VelocityY, Column::VelocityZ}) {
        append_le(out, col(c)[i]);
      }
      out.push_back(static_cast<char>(to_srgb8(col(Column::ColorR)[i])));
      out.push_back(static_cast<char>(to_srgb8(col(Column::ColorG)[i])));
      out.push_back(static_cast<char>(to_srgb8(col(Column::ColorB)[i])));
      out.push_back(static_cast<char>(std::lround(std::clamp(col(Column::ColorA)[i], 0.0F, 1.0F) * 255.0F)));
      append_le(out, col(Column::Size)[i]);
    }
    return out;
  }
  out = "x,y,z,vx,vy,vz,r,g,b,a,size,age\n";
  char line[256];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", col(Column::PositionX)[i],
                  col(Column::PositionY)[i], col(Column::PositionZ)[i], col(Column::VelocityX)[i], col(Column::VelocityY)[i],
                  col(Column::VelocityZ)[i], col(Column::ColorR)[i], col(Column::ColorG)[i], col(Column::ColorB)[i],
                  col(Column::ColorA)[i], col(Column::Size)[i], col(Column::Age)[i]);
    out += line;
  }
  return out;
}

Status write_frame(const std::string& path, const ParticleStore& store, FrameFormat format) {
  return write_file_atomically(path, frame_bytes(store, format));
}

}  // namespace kinema::particles
