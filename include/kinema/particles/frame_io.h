// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A frame of particles as a file for Blender, ParaView and friends: binary little-endian PLY (float
// x y z, float vx vy vz, uchar red green blue alpha in sRGB, float size) or CSV with a header.
// Files are written atomically (a temporary file renamed into place).
#include <string>

#include "kinema/core/result.h"
#include "kinema/particles/store.h"

namespace kinema::particles {

enum class FrameFormat { Ply, Csv };

/// The frame as file contents.
std::string frame_bytes(const ParticleStore& store, FrameFormat format);
/// Writes the frame to path atomically.
Status write_frame(const std::string& path, const ParticleStore& store, FrameFormat format);

}  // namespace kinema::particles
