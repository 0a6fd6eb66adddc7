// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/triangle_mesh.h"
#include "kinema/core/file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "kinema/core/format.h"
#include "kinema/core/math.h"

namespace kinema {
namespace {


std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The next whitespace-separated word of s, removed from s.
std::string_view word(std::string_view& s) {
  s = trim(s);
  std::size_t n = 0;
  while (n < s.size() && s[n] != ' ' && s[n] != '\t') ++n;
  const std::string_view w = s.substr(0, n);
  s.remove_prefix(n);
  return w;
}

}  // namespace

Status TriangleMesh::validate() const {
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!finite(positions[i])) return fail("vertex " + std::to_string(i) + ": not a finite position");
    // Beyond a million kilometres float products overflow (and nothing Kinema simulates is there).
    const glm::vec3 a = glm::abs(positions[i]);
    if (std::max({a.x, a.y, a.z}) > kMaxCoordinate) {
      return fail("vertex " + std::to_string(i) + ": a coordinate beyond 1e9 m (" + to_text(std::max({a.x, a.y, a.z})) + ")");
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (std::uint32_t v : triangles[t]) {
      if (v >= positions.size()) {
        return fail("triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) + " out of range (" +
                    std::to_string(positions.size()) + " vertices)");
      }
    }
  }
  return {};
}

double triangles_area(std::span<const glm::vec3> positions, std::span<const std::array<std::uint32_t, 3>> triangles) noexcept {
  double sum = 0.0;
  for (const auto& t : triangles) {
    const glm::dvec3 a(positions[t[0]]), b(positions[t[1]]), c(positions[t[2]]);
    sum += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  return sum;
}

double TriangleMesh::area() const noexcept { return triangles_area(positions, triangles); }

TriangleMesh TriangleMesh::transformed(const glm::vec3& offset, float scale) const {
  TriangleMesh m = *this;
  for (glm::vec3& p : m.positions) p = p * scale + offset;
  return m;
}

Result<TriangleMesh> obj_from_text(std::string_view text, const std::string& name) {
  TriangleMesh mesh;
  std::size_t line_no = 0;
  std::vector<std::uint32_t> face;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_no;
    const std::string at = name + ":" + std::to_string(line_no);
    const std::string_view keyword = word(line);
    if (keyword == "v") {
      glm::vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view w = word(line);
        // from_chars for floats is missing from older libc++ (wasm); strtof on a copy is portable.
        const std::string copy(w);
        char* stop = nullptr;
        p[k] = std::strtof(copy.c_str(), &stop);
        if (copy.empty() || stop != copy.c_str() + copy.size() || !std::isfinite(p[k])) {
          return fail(at + ": expected three finite numbers after v, found \"" + copy + "\"");
        }
        if (std::abs(p[k]) > TriangleMesh::kMaxCoordinate) return fail(at + ": a coordinate beyond 1e9 m (" + copy + ")");
      }
      mesh.positions.push_back(p);
    } else if (keyword == "f") {
      face.clear();
      for (std::string_view w = word(line); !w.empty(); w = word(line)) {
        const std::string_view index = w.substr(0, w.find('/'));
        long long i = 0;
        const auto [ptr, ec] = std::from_chars(index.data(), index.data() + index.size(), i);
        if (ec != std::errc() || ptr != index.data() + index.size() || i == 0) {
          return fail(at + ": expected vertex indices after f, found \"" + std::string(w) + "\"");
        }
        const long long n = static_cast<long long>(mesh.positions.size());
        const long long resolved = i > 0 ? i - 1 : n + i;  // negative: relative to the last vertex read
        if (resolved < 0 || resolved >= n) {
          return fail(at + ": vertex " + std::to_string(i) + " does not exist (" + std::to_string(n) + " read so far)");
        }
        face.push_back(static_cast<std::uint32_t>(resolved));
      }
      if (face.size() < 3) return fail(at + ": a face needs at least 3 vertices, found " + std::to_string(face.size()));
      for (std::size_t k = 1; k + 1 < face.size(); ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
    }
  }
  if (mesh.triangles.empty()) return fail(name + ": no faces (f lines) found");
  return mesh;
}

Result<TriangleMesh> read_obj_file(const std::string& path) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  return obj_from_text(*bytes, path);
}

Result<SurfaceSampler> SurfaceSampler::build(const TriangleMesh& mesh) {
  if (auto ok = mesh.validate(); !ok) return tl::unexpected(ok.error());
  SurfaceSampler s;
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[t[0]], ab = mesh.positions[t[1]] - a, ac = mesh.positions[t[2]] - a;
    s.a_.push_back(a);
    s.ab_.push_back(ab);
    s.ac_.push_back(ac);
    sum += 0.5 * glm::length(glm::cross(glm::dvec3(ab), glm::dvec3(ac)));
    s.cumulative_.push_back(sum);
  }
  if (!(sum > 0.0)) return fail("the mesh has no area to emit from");
  for (double& c : s.cumulative_) c /= sum;
  return s;
}

void SurfaceSampler::sample(float r0, float r1, float r2, glm::vec3& point, glm::vec3& normal) const noexcept {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), static_cast<double>(r0));
  const std::size_t t = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()), cumulative_.size() - 1);
  // Uniform barycentric coordinates: fold the unit square onto the triangle.
  float u = r1, v = r2;
  if (u + v > 1.0F) {
    u = 1.0F - u;
    v = 1.0F - v;
  }
  point = a_[t] + u * ab_[t] + v * ac_[t];
  const glm::vec3 n = glm::cross(ab_[t], ac_[t]);
  const float l = glm::length(n);
  normal = l > 0.0F ? n / l : glm::vec3(0.0F, 1.0F, 0.0F);
}

std::optional<float> segment_triangle(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& a, const glm::vec3& b,
                                      const glm::vec3& c) noexcept {
  const glm::vec3 d = p1 - p0, e1 = b - a, e2 = c - a;
  const glm::vec3 h = glm::cross(d, e2);
  const float det = glm::dot(e1, h);
  // Parallel (or a degenerate triangle): no crossing. The tolerance is relative to the sizes involved.
  if (std::abs(det) <= 1e-12F * glm::dot(e1, e1) * glm::dot(d, d) + 1e-30F) return std::nullopt;
  const float inv = 1.0F / det;
  const glm::vec3 s = p0 - a;
  const float u = glm::dot(s, h) * inv;
  if (u < 0.0F || u > 1.0F) return std::nullopt;
  const glm::vec3 q = glm::cross(s, e1);
  const float v = glm::dot(d, q) * inv;
  if (v < 0.0F || u + v > 1.0F) return std::nullopt;
  const float t = glm::dot(e2, q) * inv;
  if (t < 0.0F || t > 1.0F) return std::nullopt;
  return t;
}

Result<TriangleGrid> TriangleGrid::build(TriangleMesh mesh, float cell) {
  if (auto ok = mesh.validate(); !ok) return tl::unexpected(ok.error());
  if (mesh.triangles.empty()) return fail("the mesh has no triangles");
  if (!(cell >= 0.0F) || !std::isfinite(cell)) return fail("cell size: expected >= 0, found " + to_text(cell));
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  double edges = 0.0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      lo = glm::min(lo, mesh.positions[t[k]]);
      hi = glm::max(hi, mesh.positions[t[k]]);
      edges += glm::length(glm::dvec3(mesh.positions[t[(k + 1) % 3]]) - glm::dvec3(mesh.positions[t[k]]));
    }
  }
  const glm::vec3 size = hi - lo;
  const float extent = std::max({size.x, size.y, size.z, 1e-6F});
  if (cell == 0.0F) cell = static_cast<float>(2.0 * edges / (3.0 * static_cast<double>(mesh.triangles.size())));
  // At most 2^21 cells: a mesh of tiny triangles in a large box gets coarser cells, not a huge grid.
  cell = std::max(cell, extent / 128.0F);
  if (!(cell > 0.0F) || !std::isfinite(cell)) return fail("the mesh has no extent to grid");
  TriangleGrid g;
  g.cell_ = cell;
  g.origin_ = lo - glm::vec3(cell * 0.5F);
  g.dims_ = glm::max(glm::ivec3(1), glm::ivec3(glm::floor((size + glm::vec3(cell)) / cell)) + 1);
  const std::size_t cells = static_cast<std::size_t>(g.dims_.x) * g.dims_.y * g.dims_.z;
  const auto cell_range = [&](const std::array<std::uint32_t, 3>& t, glm::ivec3& a, glm::ivec3& b) {
    glm::vec3 t_lo = glm::min(glm::min(mesh.positions[t[0]], mesh.positions[t[1]]), mesh.positions[t[2]]);
    glm::vec3 t_hi = glm::max(glm::max(mesh.positions[t[0]], mesh.positions[t[1]]), mesh.positions[t[2]]);
    a = glm::clamp(glm::ivec3(glm::floor((t_lo - g.origin_) / cell)), glm::ivec3(0), g.dims_ - 1);
    b = glm::clamp(glm::ivec3(glm::floor((t_hi - g.origin_) / cell)), glm::ivec3(0), g.dims_ - 1);
  };
  // Two passes (count, then fill): one allocation each for the cell starts and the items.
  g.cell_start_.assign(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cells; ++c) g.cell_start_[c + 1] += g.cell_start_[c];
      g.items_.resize(g.cell_start_[cells]);
      fill.assign(g.cell_start_.begin(), g.cell_start_.end() - 1);
    }
    for (std::uint32_t ti = 0; ti < mesh.triangles.size(); ++ti) {
      glm::ivec3 a, b;
      cell_range(mesh.triangles[ti], a, b);
      for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
          for (int x = a.x; x <= b.x; ++x) {
            const std::size_t c = (static_cast<std::size_t>(z) * g.dims_.y + y) * g.dims_.x + x;
            if (pass == 0) ++g.cell_start_[c + 1];
            else g.items_[fill[c]++] = ti;
          }
    }
  }
  g.mesh_ = std::move(mesh);
  return g;
}

std::optional<TriangleGrid::Hit> TriangleGrid::first_hit(const glm::vec3& p0, const glm::vec3& p1) const noexcept {
  const glm::vec3 lo = glm::min(p0, p1), hi = glm::max(p0, p1);
  const glm::vec3 grid_hi = origin_ + glm::vec3(dims_) * cell_;
  if (glm::any(glm::lessThan(hi, origin_)) || glm::any(glm::greaterThan(lo, grid_hi))) return std::nullopt;
  const glm::ivec3 a = glm::clamp(glm::ivec3(glm::floor((lo - origin_) / cell_)), glm::ivec3(0), dims_ - 1);
  const glm::ivec3 b = glm::clamp(glm::ivec3(glm::floor((hi - origin_) / cell_)), glm::ivec3(0), dims_ - 1);
  std::optional<Hit> best;
  for (int z = a.z; z <= b.z; ++z)
    for (int y = a.y; y <= b.y; ++y)
      for (int x = a.x; x <= b.x; ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * dims_.y + y) * dims_.x + x;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const auto& t = mesh_.triangles[items_[k]];
          const glm::vec3& ta = mesh_.positions[t[0]];
          const glm::vec3& tb = mesh_.positions[t[1]];
          const glm::vec3& tc = mesh_.positions[t[2]];
          const auto hit = segment_triangle(p0, p1, ta, tb, tc);
          if (!hit || (best && *hit >= best->t)) continue;
          glm::vec3 n = glm::cross(tb - ta, tc - ta);
          n /= glm::length(n);
          if (glm::dot(n, p0 - ta) < 0.0F) n = -n;
          best = Hit{*hit, n, items_[k]};
        }
      }
  return best;
}

}  // namespace kinema
