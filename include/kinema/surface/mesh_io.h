// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Surface meshes as files for Blender, ParaView and friends: Wavefront OBJ (v, vn and f a//a b//b
// c//c lines) or binary little-endian PLY (float x y z nx ny nz; faces as uchar-counted int lists).
// Files are written atomically (a temporary file renamed into place).
#include <string>

#include "kinema/core/result.h"
#include "kinema/surface/marching_cubes.h"

namespace kinema::surface {

enum class MeshFormat { Obj, Ply };

/// The mesh as file contents.
std::string mesh_bytes(const SurfaceMesh& mesh, MeshFormat format);
/// The format a path's extension names (.obj or .ply, any case); fails naming the path otherwise.
Result<MeshFormat> mesh_format_for(const std::string& path);
/// Writes the mesh to path (its format by the extension) atomically.
Status write_mesh(const std::string& path, const SurfaceMesh& mesh);

}  // namespace kinema::surface
