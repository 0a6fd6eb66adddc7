// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Surface meshes as files for Blender, ParaView and friends: Wavefront OBJ (v, vn and f a//a b//b
// c//c lines) or binary little-endian PLY (float x y z nx ny nz; faces as uchar-counted int lists).
// Files are written atomically (a temporary file renamed into place).
#include <string>
#include <string_view>

#include "kinema/core/result.h"
#include "kinema/surface/marching_cubes.h"
#include "kinema/surface/particle_surface.h"

namespace kinema::surface {

enum class MeshFormat { Obj, Ply };

/// The mesh as file contents.
std::string mesh_bytes(const SurfaceMesh& mesh, MeshFormat format);
/// The format a path's extension names (.obj or .ply, any case); fails naming the path otherwise.
Result<MeshFormat> mesh_format_for(const std::string& path);
/// Writes the mesh to path (its format by the extension) atomically.
Status write_mesh(const std::string& path, const SurfaceMesh& mesh);

/// How a scene asks for a surface mesh per frame: its "surface" object, {"voxel": V, "kernelRadius": R,
/// "field": "zhu-bridson" | "colour" | "anisotropic", "iso": C, "anisotropicSmoothing": L, "smoothing": N,
/// "format": "ply" | "obj"}, every field optional (voxel
/// and kernel radius in metres; the defaults of ParticleSurfaceDesc, and PLY).
struct SurfaceOutput {
  ParticleSurfaceDesc desc;
  MeshFormat format = MeshFormat::Ply;
};
/// Reads a "surface" object for particles of radius r; errors name the JSON path (`path`.field).
Result<SurfaceOutput> surface_output_from_json(std::string_view json_text, float particle_radius, const std::string& path = "surface");

}  // namespace kinema::surface
