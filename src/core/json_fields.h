// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Reading scene JSON field by field (internal to the modules' scene readers): each reader checks one
// value's type and range and, when wrong, names its JSON path ("emitters[0].rate: expected a number,
// found \"fast\""); objects refuse fields they do not know (a misspelling is an error, not a silent
// default).
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "kinema/core/result.h"
#include "kinema/core/triangle_mesh.h"

#ifndef KINEMA_TRY
#define KINEMA_TRY(expr)              \
  if (auto ok_ = (expr); !ok_) return tl::unexpected(ok_.error())
#endif

namespace kinema::json_fields {

using nlohmann::json;

/// The JSON of `text`, or an error giving the line and column where it stops being JSON.
inline Result<json> parse(std::string_view text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();  // "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    const auto at = what.find("at line ");
    return fail(at == std::string::npos ? "not valid JSON" : "not valid JSON " + what.substr(at));
  }
}

inline std::string show(const json& j) {
  std::string s = j.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

inline tl::unexpected<Error> wrong(const std::string& path, const std::string& expected, const json& found) {
  return fail(path + ": expected " + expected + ", found " + show(found));
}

/// Refuses the first key of j that is_field does not accept, naming it by its path.
template <class IsField>
Status known_if(const json& j, const std::string& path, const IsField& is_field) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!is_field(it.key())) return fail((path.empty() ? "" : path + ".") + it.key() + ": not a field here (a misspelling?)");
  }
  return {};
}

inline Status known(const json& j, const std::string& path, std::initializer_list<const char*> fields) {
  return known_if(j, path, [&](const std::string& key) {
    for (const char* f : fields) {
      if (key == f) return true;
    }
    return false;
  });
}

inline Status number(const json& j, const std::string& path, float& out) {
  // (A double past float's range would become infinite: refused as well.)
  if (!j.is_number() || !std::isfinite(j.get<double>()) || !std::isfinite(j.get<float>())) return wrong(path, "a number", j);
  out = j.get<float>();
  return {};
}

/// A number within [lo, hi].
inline Status number_in(const json& j, const std::string& path, float& out, float lo, float hi) {
  if (!j.is_number() || !std::isfinite(j.get<double>()) || j.get<double>() < lo || j.get<double>() > hi) {
    return wrong(path, "a number from " + std::to_string(lo) + " to " + std::to_string(hi), j);
  }
  out = j.get<float>();
  return {};
}

/// [x, y, z] into anything with x, y and z.
template <class V>
Status vec3(const json& j, const std::string& path, V& out) {
  if (!j.is_array() || j.size() != 3) return wrong(path, "[x, y, z]", j);
  KINEMA_TRY(number(j[0], path + "[0]", out.x));
  KINEMA_TRY(number(j[1], path + "[1]", out.y));
  KINEMA_TRY(number(j[2], path + "[2]", out.z));
  return {};
}

inline Status boolean(const json& j, const std::string& path, bool& out) {
  if (!j.is_boolean()) return wrong(path, "true or false", j);
  out = j.get<bool>();
  return {};
}

inline Status integer(const json& j, const std::string& path, int& out, long long lo, long long hi) {
  if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi) {
    return wrong(path, "an integer from " + std::to_string(lo) + " to " + std::to_string(hi), j);
  }
  out = static_cast<int>(j.get<long long>());
  return {};
}

/// A triangle mesh: {"obj": "file.obj"} or {"ply": "file.ply"} (relative to the scene's folder base)
/// or {"vertices": [[x, y, z], ...], "triangles": [[a, b, c], ...]}, optionally moved by "position"
/// and scaled by "scale" first.
inline Result<TriangleMesh> mesh(const json& j, const std::string& path, const std::string& base) {
  if (!j.is_object()) return wrong(path, "{\"obj\": file}, {\"ply\": file} or {\"vertices\", \"triangles\"}", j);
  KINEMA_TRY(known(j, path, {"obj", "ply", "vertices", "triangles", "position", "scale"}));
  TriangleMesh m;
  if (j.contains("obj") || j.contains("ply")) {
    const char* key = j.contains("obj") ? "obj" : "ply";
    if (!j[key].is_string()) return wrong(path + "." + key, "a file name", j[key]);
    const std::string file = j[key].get<std::string>();
    const std::string full = file.starts_with('/') || base.empty() ? file : base + "/" + file;
    auto read = j.contains("obj") ? read_obj_file(full) : read_ply_file(full);
    if (!read) return tl::unexpected(read.error().within(path + "." + key));
    m = std::move(*read);
  } else {
    if (!j.contains("vertices") || !j["vertices"].is_array()) return wrong(path + ".vertices", "an array of [x, y, z]", j.value("vertices", json()));
    if (!j.contains("triangles") || !j["triangles"].is_array()) return wrong(path + ".triangles", "an array of [a, b, c]", j.value("triangles", json()));
    for (std::size_t k = 0; k < j["vertices"].size(); ++k) {
      glm::vec3 v;
      KINEMA_TRY(vec3(j["vertices"][k], path + ".vertices[" + std::to_string(k) + "]", v));
      m.positions.push_back(v);
    }
    for (std::size_t k = 0; k < j["triangles"].size(); ++k) {
      const json& t = j["triangles"][k];
      const std::string at = path + ".triangles[" + std::to_string(k) + "]";
      if (!t.is_array() || t.size() != 3) return wrong(at, "[a, b, c] vertex indices", t);
      std::array<std::uint32_t, 3> tri{};
      for (std::size_t c = 0; c < 3; ++c) {
        if (!t[c].is_number_unsigned() || t[c].get<unsigned long long>() >= m.positions.size()) {
          return wrong(at + "[" + std::to_string(c) + "]", "a vertex index below " + std::to_string(m.positions.size()), t[c]);
        }
        tri[c] = static_cast<std::uint32_t>(t[c].get<unsigned long long>());
      }
      m.triangles.push_back(tri);
    }
    if (m.triangles.empty()) return fail(path + ".triangles: expected at least one triangle");
  }
  glm::vec3 offset(0.0F);
  float scale = 1.0F;
  if (j.contains("position")) KINEMA_TRY(vec3(j["position"], path + ".position", offset));
  if (j.contains("scale")) KINEMA_TRY(number(j["scale"], path + ".scale", scale));
  return m.transformed(offset, scale);
}

}  // namespace kinema::json_fields
