// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/surface/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "core/json_fields.h"
#include "kinema/core/bytes.h"
#include "kinema/core/file.h"

namespace kinema::surface {

namespace {

void append_obj(std::string& out, const SurfaceMesh& mesh) {
  char line[128];
  out += "# Kinema surface: " + std::to_string(mesh.positions.size()) + " vertices, " + std::to_string(mesh.triangles.size()) + " triangles\n";
  for (const auto& p : mesh.positions) out.append(line, static_cast<std::size_t>(std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x, p.y, p.z)));
  for (const auto& q : mesh.normals) out.append(line, static_cast<std::size_t>(std::snprintf(line, sizeof line, "vn %.6g %.6g %.6g\n", q.x, q.y, q.z)));
  for (const auto& t : mesh.triangles) {
    const unsigned a = t[0] + 1, b = t[1] + 1, c = t[2] + 1;
    out.append(line, static_cast<std::size_t>(std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", a, a, b, b, c, c)));
  }
}

void append_ply(std::string& out, const SurfaceMesh& mesh) {
  out += "ply\nformat binary_little_endian 1.0\ncomment Kinema surface\n";
  out += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.positions.size() * 24 + mesh.triangles.size() * 13);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int a = 0; a < 3; ++a) append_le(out, mesh.positions[i][a]);
    for (int a = 0; a < 3; ++a) append_le(out, mesh.normals[i][a]);
  }
  for (const auto& t : mesh.triangles) {
    out.push_back(3);
    for (const auto v : t) append_le(out, static_cast<std::int32_t>(v));
  }
}

}  // namespace

std::string mesh_bytes(const SurfaceMesh& mesh, MeshFormat format) {
  std::string out;
  if (format == MeshFormat::Obj) {
    append_obj(out, mesh);
  } else {
    append_ply(out, mesh);
  }
  return out;
}

Result<MeshFormat> mesh_format_for(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.ends_with(".obj")) return MeshFormat::Obj;
  if (lower.ends_with(".ply")) return MeshFormat::Ply;
  return fail(path + ": expected a .obj or .ply file name");
}

Status write_mesh(const std::string& path, const SurfaceMesh& mesh) {
  const auto format = mesh_format_for(path);
  if (!format) return tl::unexpected(format.error());
  return write_file_atomically(path, mesh_bytes(mesh, *format));
}

Result<SurfaceOutput> surface_output_from_json(std::string_view json_text, float particle_radius, const std::string& path) {
  using json_fields::json;
  const json j = json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail(path + ": expected an object");
  KINEMA_TRY(json_fields::known(j, path, {"voxel", "kernelRadius", "field", "iso", "anisotropicSmoothing", "format", "smoothing"}));
  SurfaceOutput out;
  out.desc.particle_radius = particle_radius;
  if (j.contains("voxel")) KINEMA_TRY(json_fields::number_in(j["voxel"], path + ".voxel", out.desc.voxel, particle_radius / 8.0F, 64.0F * particle_radius));
  if (j.contains("kernelRadius")) {
    KINEMA_TRY(json_fields::number_in(j["kernelRadius"], path + ".kernelRadius", out.desc.kernel_radius, particle_radius, 64.0F * particle_radius));
  }
  if (j.contains("field") && (!j["field"].is_string() || !field_kind_from_string(j["field"].get<std::string>(), out.desc.field))) {
    return json_fields::wrong(path + ".field", "\"zhu-bridson\", \"colour\" or \"anisotropic\"", j["field"]);
  }
  if (j.contains("iso")) KINEMA_TRY(json_fields::number_in(j["iso"], path + ".iso", out.desc.iso, 0.01F, 0.99F));
  if (j.contains("anisotropicSmoothing")) {
    KINEMA_TRY(json_fields::number_in(j["anisotropicSmoothing"], path + ".anisotropicSmoothing", out.desc.anisotropic_smoothing, 0.0F, 1.0F));
  }
  if (j.contains("smoothing")) {
    if (!j["smoothing"].is_number_integer() || j["smoothing"].get<long long>() < 0 || j["smoothing"].get<long long>() > 100) {
      return json_fields::wrong(path + ".smoothing", "0 .. 100 iterations", j["smoothing"]);
    }
    out.desc.smoothing_iterations = j["smoothing"].get<int>();
  }
  if (j.contains("format")) {
    if (j["format"] == "obj") {
      out.format = MeshFormat::Obj;
    } else if (j["format"] != "ply") {
      return json_fields::wrong(path + ".format", "\"ply\" or \"obj\"", j["format"]);
    }
  }
  return out;
}

}  // namespace kinema::surface
