// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// PLY meshes (Turk 1994; the format Blender, MeshLab and ParaView write): ascii, binary little- and
// big-endian; the vertex element's x, y, z of any scalar type and the face element's index list,
// every other element and property skipped by its size. No PLY reader is packaged in Debian (the
// C++ ones, tinyply and happly, are not), and this is all obstacles need.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "kinema/core/triangle_mesh.h"
#include "kinema/core/file.h"
#include "kinema/core/format.h"

namespace kinema {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool scalar_from(std::string_view t, Scalar& s) {
  static constexpr std::pair<std::string_view, Scalar> kNames[] = {
      {"char", Scalar::Int8},     {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},    {"uint8", Scalar::UInt8},
      {"short", Scalar::Int16},   {"int16", Scalar::Int16},     {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16},
      {"int", Scalar::Int32},     {"int32", Scalar::Int32},     {"uint", Scalar::UInt32},    {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64}, {"float64", Scalar::Float64}};
  for (const auto& [name, value] : kNames) {
    if (name == t) {
      s = value;
      return true;
    }
  }
  return false;
}

std::size_t size_of(Scalar s) {
  switch (s) {
    case Scalar::Int8:
    case Scalar::UInt8: return 1;
    case Scalar::Int16:
    case Scalar::UInt16: return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  Scalar type = Scalar::Float32;
  bool list = false;
  Scalar count_type = Scalar::UInt8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

// Reads scalars from the body, ascii or binary, and says where it is for errors.
class Body {
 public:
  Body(std::string_view bytes, int format, std::string name) : bytes_(bytes), format_(format), name_(std::move(name)) {}

  bool read(Scalar type, double& out) {
    if (format_ == 0) {
      while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_])) != 0) ++pos_;
      const std::size_t start = pos_;
      while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_])) == 0) ++pos_;
      if (start == pos_) return false;
      const std::string copy(bytes_.substr(start, pos_ - start));
      char* stop = nullptr;
      out = std::strtod(copy.c_str(), &stop);
      return stop == copy.c_str() + copy.size();
    }
    const std::size_t n = size_of(type);
    if (pos_ + n > bytes_.size()) return false;
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == 2) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    switch (type) {
      case Scalar::Int8: out = static_cast<std::int8_t>(b[0]); break;
      case Scalar::UInt8: out = b[0]; break;
      case Scalar::Int16: out = load<std::int16_t>(b); break;
      case Scalar::UInt16: out = load<std::uint16_t>(b); break;
      case Scalar::Int32: out = load<std::int32_t>(b); break;
      case Scalar::UInt32: out = load<std::uint32_t>(b); break;
      case Scalar::Float32: out = load<float>(b); break;
      case Scalar::Float64: out = load<double>(b); break;
    }
    return true;
  }
  [[nodiscard]] std::string where(const std::string& element, std::size_t index) const {
    return name_ + ": " + element + " " + std::to_string(index);
  }

 private:
  template <class T>
  static double load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
  int format_;  // 0 ascii, 1 binary little-endian, 2 binary big-endian
  std::string name_;
};

}  // namespace

namespace {

// The vertices and faces, which may be none (a point cloud).
Result<TriangleMesh> parse_ply(std::string_view bytes, const std::string& name) {
  // The header, line by line.
  if (!bytes.starts_with("ply")) return fail(name + ": not a PLY file (it does not start with \"ply\")");
  std::vector<Element> elements;
  int format = -1;
  std::size_t pos = 0, line_no = 0;
  bool ended = false;
  while (pos < bytes.size() && !ended) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) break;
    std::string line(bytes.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    const std::string at = name + ":" + std::to_string(line_no);
    if (keyword == "format") {
      std::string f;
      words >> f;
      format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -2;
      if (format == -2) return fail(at + ": unknown format \"" + f + "\"");
    } else if (keyword == "element") {
      Element e;
      long long count = -1;
      words >> e.name >> count;
      if (e.name.empty() || count < 0 || count > (1LL << 31)) return fail(at + ": expected \"element NAME COUNT\"");
      e.count = static_cast<std::size_t>(count);
      elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (elements.empty()) return fail(at + ": a property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.list = true;
        if (!scalar_from(count_type, p.count_type) || !scalar_from(item_type, p.type)) return fail(at + ": unknown list types");
      } else {
        words >> p.name;
        if (!scalar_from(type, p.type)) return fail(at + ": unknown property type \"" + type + "\"");
      }
      elements.back().properties.push_back(p);
    } else if (keyword == "end_header") {
      ended = true;
    } else if (keyword != "comment" && keyword != "obj_info" && keyword != "ply" && !keyword.empty()) {
      return fail(at + ": unknown header line \"" + line + "\"");
    }
  }
  if (!ended) return fail(name + ": the header has no end_header");
  if (format < 0) return fail(name + ": the header has no format line");

  TriangleMesh mesh;
  Body body(bytes.substr(pos), format, name);
  bool seen_vertices = false;
  for (const Element& e : elements) {
    const bool vertices = e.name == "vertex", faces = e.name == "face";
    int ix = -1, iy = -1, iz = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      if (e.properties[k].list) continue;
      if (e.properties[k].name == "x") ix = static_cast<int>(k);
      if (e.properties[k].name == "y") iy = static_cast<int>(k);
      if (e.properties[k].name == "z") iz = static_cast<int>(k);
    }
    if (vertices && (ix < 0 || iy < 0 || iz < 0)) return fail(name + ": the vertex element has no x, y and z");
    if (vertices) seen_vertices = true;
    if (faces && !seen_vertices) return fail(name + ": faces before the vertices");
    std::vector<std::uint32_t> face;
    for (std::size_t i = 0; i < e.count; ++i) {
      glm::vec3 p(0.0F);
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        if (prop.list) {
          double count = 0.0;
          if (!body.read(prop.count_type, count) || !(count >= 0.0 && count <= 1.0e6)) return fail(body.where(e.name, i) + ": a bad list count");
          face.clear();
          for (std::size_t c = 0; c < static_cast<std::size_t>(count); ++c) {
            double v = 0.0;
            if (!body.read(prop.type, v)) return fail(body.where(e.name, i) + ": the file ends inside it");
            if (faces && (prop.name == "vertex_indices" || prop.name == "vertex_index")) {
              if (!(v >= 0.0) || v >= static_cast<double>(mesh.positions.size())) {
                // (the value as read: an ascii file may hold any number there, 3.7e132 or nan)
                return fail(body.where(e.name, i) + ": vertex index " + to_text(v) + " is not below " + std::to_string(mesh.positions.size()));
              }
              face.push_back(static_cast<std::uint32_t>(v));
            }
          }
          for (std::size_t c = 2; c < face.size(); ++c) mesh.triangles.push_back({face[0], face[c - 1], face[c]});
          continue;
        }
        double v = 0.0;
        if (!body.read(prop.type, v)) return fail(body.where(e.name, i) + ": the file ends inside it (or a value is not a number)");
        if (vertices) {
          const int kk = static_cast<int>(k);
          const int axis = kk == ix ? 0 : kk == iy ? 1 : kk == iz ? 2 : -1;
          if (axis >= 0) {
            if (!std::isfinite(v) || std::abs(v) > TriangleMesh::kMaxCoordinate) return fail(body.where(e.name, i) + ": a coordinate that is not finite or beyond 1e9 m");
            p[axis] = static_cast<float>(v);
          }
        }
      }
      if (vertices) mesh.positions.push_back(p);
    }
  }
  return mesh;
}

}  // namespace

Result<TriangleMesh> ply_from_bytes(std::string_view bytes, const std::string& name) {
  auto mesh = parse_ply(bytes, name);
  if (mesh && mesh->triangles.empty()) return fail(name + ": no faces (a point cloud, not a mesh)");
  return mesh;
}

Result<std::vector<glm::vec3>> ply_points_from_bytes(std::string_view bytes, const std::string& name) {
  auto mesh = parse_ply(bytes, name);
  if (!mesh) return tl::unexpected(mesh.error());
  return std::move(mesh->positions);
}

Result<std::vector<glm::vec3>> read_ply_points_file(const std::string& path) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  return ply_points_from_bytes(*bytes, path);
}

Result<TriangleMesh> read_ply_file(const std::string& path) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  return ply_from_bytes(*bytes, path);
}

Result<TriangleMesh> read_mesh_file(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.ends_with(".ply")) return read_ply_file(path);
  if (lower.ends_with(".obj")) return read_obj_file(path);
  return fail(path + ": expected an .obj or .ply mesh");
}

}  // namespace kinema
