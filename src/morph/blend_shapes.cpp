// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/morph/blend_shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "core/simd4.h"

namespace kinema::morph {
namespace {

// What a vector's size should be for one value triple per vertex; "" when it is, else the problem.
std::string per_vertex(std::span<const float> v, std::size_t vertices, const char* field) {
  if (v.size() != 3 * vertices) {
    return std::string(field) + " has " + std::to_string(v.size()) + " values for " + std::to_string(vertices) + " vertices (3 each)";
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return std::string(field) + ": value " + std::to_string(i) + " (vertex " + std::to_string(i / 3) + ") is not finite";
  }
  return "";
}

}  // namespace

Result<RawBlendShapes> blend_shapes_from_gltf(const anim::GltfMorphPrimitive& p, const std::string& source) {
  const std::string at = source + ": meshes[" + std::to_string(p.mesh) + "].primitives[" + std::to_string(p.primitive) + "]";
  RawBlendShapes raw;
  raw.positions = p.positions;
  raw.normals = p.normals;
  const std::size_t vertices = p.positions.size() / 3;
  if (p.mode == 4) {
    if (p.indices.empty()) {
      raw.triangles.resize(vertices - vertices % 3);
      for (std::size_t i = 0; i < raw.triangles.size(); ++i) raw.triangles[i] = static_cast<std::uint32_t>(i);
    } else {
      if (p.indices.size() % 3 != 0) return fail(at + ".indices: " + std::to_string(p.indices.size()) + " indices, not whole triangles");
      raw.triangles = p.indices;
    }
  }
  std::set<std::string> used;
  for (std::size_t t = 0; t < p.position_targets.size(); ++t) {
    RawShape shape;
    shape.name = t < p.target_names.size() && !p.target_names[t].empty() ? p.target_names[t] : "target " + std::to_string(t);
    const std::string base = shape.name;
    for (int k = 2; used.count(shape.name) != 0; ++k) shape.name = base + " (" + std::to_string(k) + ")";
    used.insert(shape.name);
    shape.positions = p.position_targets[t];
    if (t < p.normal_targets.size()) shape.normals = p.normal_targets[t];
    raw.shapes.push_back(std::move(shape));
  }
  return raw;
}

Result<BlendShapeSet> BlendShapeSet::build(const RawBlendShapes& raw) {
  if (raw.positions.empty() || raw.positions.size() % 3 != 0) {
    return fail("positions: " + std::to_string(raw.positions.size()) + " values, not x, y, z for one or more vertices");
  }
  const std::size_t vertices = raw.positions.size() / 3;
  if (vertices > (1U << 26)) return fail("positions: " + std::to_string(vertices) + " vertices is absurd (at most 2^26)");
  if (auto why = per_vertex(raw.positions, vertices, "positions"); !why.empty()) return fail(why);
  if (!raw.normals.empty()) {
    if (auto why = per_vertex(raw.normals, vertices, "normals"); !why.empty()) return fail(why);
  }
  if (raw.triangles.size() % 3 != 0) return fail("triangles: " + std::to_string(raw.triangles.size()) + " indices, not whole triangles");
  for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
    if (raw.triangles[i] >= vertices) {
      return fail("triangles[" + std::to_string(i) + "]: vertex " + std::to_string(raw.triangles[i]) + " of " + std::to_string(vertices));
    }
  }
  BlendShapeSet out;
  out.vertex_count_ = vertices;
  std::vector<std::span<const float>> positions, normals;
  bool any_normals = false;
  for (std::size_t s = 0; s < raw.shapes.size(); ++s) {
    const RawShape& shape = raw.shapes[s];
    const std::string at = "shapes[" + std::to_string(s) + "] (" + shape.name + ")";
    if (shape.name.empty()) return fail("shapes[" + std::to_string(s) + "]: a shape needs a name");
    for (std::size_t k = 0; k < s; ++k) {
      if (raw.shapes[k].name == shape.name) return fail(at + ": the name is used by shapes[" + std::to_string(k) + "] too");
    }
    if (auto why = per_vertex(shape.positions, vertices, "positions"); !why.empty()) return fail(at + ": " + why);
    if (!shape.normals.empty()) {
      if (auto why = per_vertex(shape.normals, vertices, "normals"); !why.empty()) return fail(at + ": " + why);
      any_normals = true;
    }
    for (std::size_t d = 0; d < shape.drivers.size(); ++d) {
      const int driver = shape.drivers[d];
      const std::string dat = at + ": drivers[" + std::to_string(d) + "]";
      if (driver < 0 || driver >= static_cast<int>(raw.shapes.size())) return fail(dat + ": shape " + std::to_string(driver) + " does not exist");
      if (driver == static_cast<int>(s)) return fail(dat + ": a corrective cannot drive itself");
      if (!raw.shapes[static_cast<std::size_t>(driver)].drivers.empty()) return fail(dat + ": shape " + std::to_string(driver) + " is a corrective itself");
    }
    // Its displacement sets: the in-betweens by weight, then the shape itself at 1.
    std::vector<const RawInBetween*> order;
    for (std::size_t i = 0; i < shape.in_betweens.size(); ++i) {
      const RawInBetween& ib = shape.in_betweens[i];
      const std::string iat = at + ": in_betweens[" + std::to_string(i) + "]";
      if (!(ib.weight > 0.0F && ib.weight < 1.0F)) return fail(iat + ": weight " + std::to_string(ib.weight) + " is not inside (0, 1)");
      if (auto why = per_vertex(ib.positions, vertices, "positions"); !why.empty()) return fail(iat + ": " + why);
      if (!ib.normals.empty()) {
        if (auto why = per_vertex(ib.normals, vertices, "normals"); !why.empty()) return fail(iat + ": " + why);
        any_normals = true;
      }
      order.push_back(&ib);
    }
    std::sort(order.begin(), order.end(), [](const RawInBetween* a, const RawInBetween* b) { return a->weight < b->weight; });
    for (std::size_t i = 1; i < order.size(); ++i) {
      if (order[i]->weight == order[i - 1]->weight) return fail(at + ": two in-betweens at weight " + std::to_string(order[i]->weight));
    }
    const std::size_t count = order.size() + 1;
    for (std::size_t i = 0; i < count; ++i) {
      const float t = i < order.size() ? order[i]->weight : 1.0F;
      Set set;
      set.shape = static_cast<std::uint32_t>(s);
      set.from = i == 0 ? 0.0F : order[i - 1]->weight;
      set.at = t;
      set.to = i + 1 < order.size() ? order[i + 1]->weight : 1.0F;
      set.first = i == 0;
      set.last = i + 1 == count;
      set.before_last = i + 2 == count;
      out.sets_.push_back(set);
      positions.emplace_back(i < order.size() ? std::span<const float>(order[i]->positions) : std::span<const float>(shape.positions));
      normals.emplace_back(i < order.size() ? std::span<const float>(order[i]->normals) : std::span<const float>(shape.normals));
    }
    out.names_.push_back(shape.name);
    out.drivers_.push_back(shape.drivers);
  }
  out.neutral_ = raw.positions;
  out.neutral_normals_ = raw.normals;
  out.triangles_ = raw.triangles;
  add_deltas(positions, vertices, out.position_deltas_);
  if (any_normals) add_deltas(normals, vertices, out.normal_deltas_);
  // Each vertex's triangles.
  out.vertex_triangle_begin_.assign(vertices + 1, 0);
  for (const std::uint32_t v : out.triangles_) ++out.vertex_triangle_begin_[v + 1];
  for (std::size_t v = 0; v < vertices; ++v) out.vertex_triangle_begin_[v + 1] += out.vertex_triangle_begin_[v];
  out.vertex_triangles_.resize(out.triangles_.size());
  std::vector<std::uint32_t> fill(out.vertex_triangle_begin_.begin(), out.vertex_triangle_begin_.end() - 1);
  for (std::size_t i = 0; i < out.triangles_.size(); ++i) out.vertex_triangles_[fill[out.triangles_[i]]++] = static_cast<std::uint32_t>(i / 3);
  return out;
}

void BlendShapeSet::add_deltas(const std::vector<std::span<const float>>& per_set, std::size_t vertices, Deltas& out) {
  const std::size_t blocks = (vertices + kBlock - 1) / kBlock;
  out.block_begin.assign(1, 0);
  const auto moves = [](std::span<const float> d, std::size_t v) { return d[3 * v] != 0.0F || d[3 * v + 1] != 0.0F || d[3 * v + 2] != 0.0F; };
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t v0 = b * kBlock, n = std::min(kBlock, vertices - v0);
    for (std::size_t k = 0; k < per_set.size(); ++k) {
      const std::span<const float> d = per_set[k];
      if (d.empty()) continue;
      std::size_t moved = 0;
      for (std::size_t v = v0; v < v0 + n; ++v) moved += moves(d, v) ? 1 : 0;
      if (moved == 0) continue;
      Entry e;
      e.set = static_cast<std::uint32_t>(k);
      // Dense from 20% of the block: a dense vertex costs about a fifth of a sparse one to add.
      if (10 * moved >= 2 * kBlock) {
        e.count = 0;
        e.offset = static_cast<std::uint32_t>(out.dense.size());
        out.dense.insert(out.dense.end(), d.begin() + static_cast<std::ptrdiff_t>(3 * v0), d.begin() + static_cast<std::ptrdiff_t>(3 * (v0 + n)));
        out.dense.resize(out.dense.size() + 3 * (kBlock - n), 0.0F);
      } else {
        e.count = static_cast<std::uint32_t>(moved);
        e.offset = static_cast<std::uint32_t>(out.sparse.size());
        for (std::size_t v = v0; v < v0 + n; ++v) {
          if (moves(d, v)) out.sparse.push_back({static_cast<std::uint32_t>(v - v0), {d[3 * v], d[3 * v + 1], d[3 * v + 2]}});
        }
      }
      out.entries.push_back(e);
    }
    out.block_begin.push_back(static_cast<std::uint32_t>(out.entries.size()));
  }
}

int BlendShapeSet::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::size_t BlendShapeSet::stored_displacements() const noexcept {
  return position_deltas_.dense.size() / 3 + position_deltas_.sparse.size();
}

void BlendShapeSet::displacement_weights(std::span<const float> weights, std::span<float> out) const noexcept {
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    const Set& s = sets_[k];
    float x = 1.0F;
    if (drivers_[s.shape].empty()) {
      x = s.shape < weights.size() ? weights[s.shape] : 0.0F;
    } else {
      for (const int d : drivers_[s.shape]) x *= static_cast<std::size_t>(d) < weights.size() ? weights[static_cast<std::size_t>(d)] : 0.0F;
    }
    // The hat function of the in-between at `at` between its neighbours (Maya's linear in-betweens):
    // 1 at `at`, 0 at the neighbours; the first extended below 0, the last two past 1.
    float w = 0.0F;
    if (x <= s.at) {
      w = s.first ? x / s.at : (x <= s.from ? 0.0F : (x - s.from) / (s.at - s.from));
    } else if (s.last) {
      w = (x - s.from) / (s.at - s.from);
    } else if (x < s.to || s.before_last) {
      w = (s.to - x) / (s.to - s.at);
    }
    out[k] = w;
  }
}

void BlendShapeSet::evaluate_block(const Deltas& deltas, std::span<const float> base, std::size_t block, std::span<const float> set_weights,
                                   std::span<float> out) const noexcept {
  const std::size_t v0 = block * kBlock, n = std::min(kBlock, vertex_count_ - v0), floats = 3 * n;
  float* o = out.data() + 3 * v0;
  std::copy(base.begin() + static_cast<std::ptrdiff_t>(3 * v0), base.begin() + static_cast<std::ptrdiff_t>(3 * v0 + floats), o);
  // The dense entries first, sixteen floats of the block at a time in registers over all of them
  // (each output value loaded and stored once, not once per shape), in batches of up to 64 shapes;
  // then the sparse ones. The same order in every build and on every thread count.
  constexpr std::size_t kBatch = 64;
  const float* data[kBatch];
  float weights[kBatch];
  std::size_t batch = 0;
  const auto flush = [&]() {
    std::size_t i = 0;
    for (; i + 16 <= floats; i += 16) {
      simd::F4 a0 = simd::load4(o + i), a1 = simd::load4(o + i + 4), a2 = simd::load4(o + i + 8), a3 = simd::load4(o + i + 12);
      for (std::size_t k = 0; k < batch; ++k) {
        const simd::F4 w4 = simd::splat4(weights[k]);
        const float* d = data[k] + i;
        a0 = simd::add4(a0, simd::mul4(w4, simd::load4(d)));
        a1 = simd::add4(a1, simd::mul4(w4, simd::load4(d + 4)));
        a2 = simd::add4(a2, simd::mul4(w4, simd::load4(d + 8)));
        a3 = simd::add4(a3, simd::mul4(w4, simd::load4(d + 12)));
      }
      simd::store4(o + i, a0);
      simd::store4(o + i + 4, a1);
      simd::store4(o + i + 8, a2);
      simd::store4(o + i + 12, a3);
    }
    for (; i < floats; ++i) {
      for (std::size_t k = 0; k < batch; ++k) o[i] += weights[k] * data[k][i];
    }
    batch = 0;
  };
  const std::uint32_t begin = deltas.block_begin[block], end = deltas.block_begin[block + 1];
  for (std::uint32_t e = begin; e < end; ++e) {
    const Entry& entry = deltas.entries[e];
    if (entry.count != 0) continue;
    const float w = set_weights[entry.set];
    if (w == 0.0F) continue;
    weights[batch] = w;
    data[batch] = deltas.dense.data() + entry.offset;
    if (++batch == kBatch) flush();
  }
  if (batch > 0) flush();
  for (std::uint32_t e = begin; e < end; ++e) {
    const Entry& entry = deltas.entries[e];
    if (entry.count == 0) continue;
    const float w = set_weights[entry.set];
    if (w == 0.0F) continue;
    const Sparse* item = deltas.sparse.data() + entry.offset;
    for (std::uint32_t k = 0; k < entry.count; ++k, ++item) {
      float* p = o + 3 * item->vertex;
      p[0] += w * item->d[0];
      p[1] += w * item->d[1];
      p[2] += w * item->d[2];
    }
  }
}

void BlendShapeSet::evaluate(std::span<const float> weights, std::span<float> positions, std::span<float> normals, TaskSystem* tasks) const noexcept {
  if (positions.size() < 3 * vertex_count_) return;
  // The displacement sets' weights: on the stack for up to 1024 sets.
  std::array<float, 1024> small{};
  std::vector<float> large;
  std::span<float> set_weights(small.data(), std::min(small.size(), sets_.size()));
  if (sets_.size() > small.size()) {
    large.resize(sets_.size());
    set_weights = large;
  }
  displacement_weights(weights, set_weights);
  const bool blend_normals = normals.size() >= 3 * vertex_count_ && has_normal_displacements() && !neutral_normals_.empty();
  const std::size_t blocks = (vertex_count_ + kBlock - 1) / kBlock;
  const auto run = [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; ++b) {
      evaluate_block(position_deltas_, neutral_, b, set_weights, positions);
      if (!blend_normals) continue;
      evaluate_block(normal_deltas_, neutral_normals_, b, set_weights, normals);
      for (std::size_t v = b * kBlock; v < std::min(vertex_count_, (b + 1) * kBlock); ++v) {
        float* q = normals.data() + 3 * v;
        const float len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        if (len > 0.0F) {
          q[0] /= len;
          q[1] /= len;
          q[2] /= len;
        }
      }
    }
  };
  constexpr std::size_t kGrain = 16;
  if (tasks != nullptr && tasks->thread_count() > 1 && blocks > kGrain) {
    tasks->parallel_for(blocks, kGrain, run);
  } else {
    run(0, blocks);
  }
  if (normals.size() < 3 * vertex_count_ || blend_normals) return;
  if (!triangles_.empty()) {
    recompute_normals(positions, normals, tasks);
  } else if (!neutral_normals_.empty()) {
    std::copy(neutral_normals_.begin(), neutral_normals_.end(), normals.begin());
  }
}

void BlendShapeSet::recompute_normals(std::span<const float> positions, std::span<float> normals, TaskSystem* tasks) const noexcept {
  if (positions.size() < 3 * vertex_count_ || normals.size() < 3 * vertex_count_) return;
  const auto at = [&](std::uint32_t v) { return glm::vec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]); };
  // Each triangle's cross product once (twice its area, along its normal), then each vertex's sum of
  // its triangles' in their order. The products live in the calling thread's scratch, which grows to
  // the largest mesh once and is kept.
  thread_local std::vector<glm::vec3> faces;
  const std::size_t triangle_count = triangles_.size() / 3;
  if (faces.size() < triangle_count) faces.resize(triangle_count);
  glm::vec3* face = faces.data();
  const auto cross = [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      const std::uint32_t* v = triangles_.data() + 3 * t;
      const glm::vec3 a = at(v[0]);
      face[t] = glm::cross(at(v[1]) - a, at(v[2]) - a);
    }
  };
  const auto sum = [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      glm::vec3 total(0.0F);
      for (std::uint32_t k = vertex_triangle_begin_[v]; k < vertex_triangle_begin_[v + 1]; ++k) total += face[vertex_triangles_[k]];
      const float len = glm::length(total);
      glm::vec3 n = len > 0.0F ? total / len : glm::vec3(0.0F, 0.0F, 1.0F);
      if (!(len > 0.0F) && !neutral_normals_.empty()) n = glm::vec3(neutral_normals_[3 * v], neutral_normals_[3 * v + 1], neutral_normals_[3 * v + 2]);
      normals[3 * v] = n.x;
      normals[3 * v + 1] = n.y;
      normals[3 * v + 2] = n.z;
    }
  };
  constexpr std::size_t kGrain = 2048;
  const bool threads = tasks != nullptr && tasks->thread_count() > 1;
  if (threads && triangle_count > kGrain) {
    tasks->parallel_for(triangle_count, kGrain, cross);
  } else {
    cross(0, triangle_count);
  }
  if (threads && vertex_count_ > kGrain) {
    tasks->parallel_for(vertex_count_, kGrain, sum);
  } else {
    sum(0, vertex_count_);
  }
}

}  // namespace kinema::morph
