// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/anim/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <set>
#include <span>
#include <sstream>

#include <glm/gtx/matrix_decompose.hpp>
#include "anim/tinygltf_config.h"

#include "kinema/core/file.h"
#include "kinema/core/format.h"

namespace kinema::anim {
namespace {

using tinygltf::Model;

int component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return 4;
    default: return 0;
  }
}

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "another matrix type";
  }
}

// Where an accessor's elements lie: checked against the file's buffer views and buffers, so that
// every element base + i * stride .. + element is inside its buffer.
struct AccessorBytes {
  const unsigned char* base = nullptr;  // nullptr: no buffer view (glTF: all zeros)
  std::size_t stride = 0;
  std::size_t count = 0;
  int components = 0;
  int component_size = 0;
  int component_type = 0;
  bool normalized = false;
};

// Buffer view `view`'s bytes, checked against its buffer (where a missing or short .bin shows).
Result<std::span<const unsigned char>> view_span(const Model& m, int view, const std::string& where) {
  if (view < 0 || view >= static_cast<int>(m.bufferViews.size())) return fail(where + ": bufferView " + std::to_string(view) + " does not exist");
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(view)];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) {
    return fail(where + ": bufferView " + std::to_string(view) + " names buffer " + std::to_string(v.buffer) + ", which does not exist");
  }
  const std::vector<unsigned char>& data = m.buffers[static_cast<std::size_t>(v.buffer)].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
    return fail(where + ": bufferView " + std::to_string(view) + " (" + std::to_string(v.byteLength) + " bytes at " + std::to_string(v.byteOffset) +
                ") runs past the end of buffer " + std::to_string(v.buffer) + " (" + std::to_string(data.size()) +
                " bytes; is a .bin file missing or short?)");
  }
  return std::span<const unsigned char>(data.data() + v.byteOffset, v.byteLength);
}

// `components_ok` says what is wrong with the accessor's component type ("" when nothing is); it is
// asked before the bytes are checked, so that a wrong type is named as such.
template <class ComponentsOk>
Result<AccessorBytes> accessor_bytes(const Model& m, int index, int want_type, const ComponentsOk& components_ok) {
  const std::string where = "accessor " + std::to_string(index);
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) {
    return fail(where + ": no such accessor (the file has " + std::to_string(m.accessors.size()) + ")");
  }
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  if (a.type != want_type) return fail(where + ": expected type " + type_name(want_type) + ", found " + type_name(a.type));
  AccessorBytes out;
  out.components = type_components(a.type);
  out.component_size = component_size(a.componentType);
  out.component_type = a.componentType;
  out.normalized = a.normalized;
  out.count = a.count;
  if (out.component_size == 0) return fail(where + ": component type " + std::to_string(a.componentType) + " is not a glTF type");
  if (const std::string why = components_ok(a.componentType, a.normalized); !why.empty()) return fail(where + ": " + why);
  if (a.count > 100'000'000) return fail(where + ": count " + std::to_string(a.count) + " is absurd");
  if (a.bufferView < 0) {
    // All zeros (a sparse accessor's base, typically): no bytes vouch for the count, so cap it.
    if (a.count * static_cast<std::size_t>(out.components) > (std::size_t{1} << 24)) {
      return fail(where + ": " + std::to_string(a.count) + " elements without a bufferView is absurd (at most " +
                  std::to_string((std::size_t{1} << 24) / static_cast<std::size_t>(out.components)) + ")");
    }
    return out;
  }
  auto bytes = view_span(m, a.bufferView, where);
  if (!bytes) return tl::unexpected(bytes.error());
  const tinygltf::BufferView& view = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const std::size_t element = static_cast<std::size_t>(out.components * out.component_size);
  out.stride = view.byteStride > 0 ? view.byteStride : element;
  if (out.stride < element) return fail(where + ": byteStride " + std::to_string(out.stride) + " is smaller than an element");
  if (a.count > 0) {
    const std::size_t need = a.byteOffset + out.stride * (a.count - 1) + element;
    if (a.byteOffset > view.byteLength || need > view.byteLength) {
      return fail(where + ": needs " + std::to_string(need) + " bytes of bufferView " + std::to_string(a.bufferView) +
                  ", which has " + std::to_string(view.byteLength));
    }
  }
  out.base = bytes->data() + a.byteOffset;
  return out;
}

// One component at p, as a double; normalised integers decoded as glTF 2.0 section 3.11 says
// (signed: max(c / (2^(n-1) - 1), -1)).
double decode_component(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(static_cast<std::int8_t>(*p) / 127.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p / 255.0;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return std::max(v / 32767.0, -1.0);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v / 65535.0;
    }
    default: return 0.0;
  }
}

// An unsigned integer of `size` bytes (1, 2 or 4) at p.
std::uint32_t decode_unsigned(const unsigned char* p, int size) {
  if (size == 1) return *p;
  if (size == 2) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// `bytes` bytes at `offset` of buffer view `view`, checked (a sparse accessor's indices and values
// are tightly packed).
Result<const unsigned char*> view_bytes(const Model& m, int view, std::size_t offset, std::size_t bytes, const std::string& where) {
  auto span = view_span(m, view, where);
  if (!span) return tl::unexpected(span.error());
  if (offset > span->size() || bytes > span->size() - offset) {
    return fail(where + ": needs " + std::to_string(bytes) + " bytes at " + std::to_string(offset) + " of bufferView " + std::to_string(view) +
                ", which has " + std::to_string(span->size()));
  }
  return span->data() + offset;
}

// Reads an accessor as doubles (normalised integers decoded), sparse ones included: the base
// values (zeros without a buffer view), then each sparse index's element replaced by its value.
Result<std::vector<double>> read_accessor(const Model& m, int index, int want_type, bool allow_normalized) {
  const std::string where = "accessor " + std::to_string(index);
  auto bytes = accessor_bytes(m, index, want_type, [&](int type, bool normalized) {
    const bool is_float = type == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (is_float || (allow_normalized && normalized && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) return std::string();
    return std::string("expected float components") + (allow_normalized ? " or normalized integers" : "") + ", found component type " +
           std::to_string(type);
  });
  if (!bytes) return tl::unexpected(bytes.error());
  const AccessorBytes& a = *bytes;
  const int comps = a.components;
  const int csize = a.component_size;
  std::vector<double> out(a.count * static_cast<std::size_t>(comps), 0.0);
  const auto check = [&](double v, std::size_t i, int c, const char* part) -> Status {
    if (std::isfinite(v)) return {};
    return fail(where + ": " + part + "element " + std::to_string(i) + " component " + std::to_string(c) + " is not a finite number");
  };
  if (a.base != nullptr) {
    for (std::size_t i = 0; i < a.count; ++i) {
      for (int c = 0; c < comps; ++c) {
        const double v = decode_component(a.base + i * a.stride + static_cast<std::size_t>(c * csize), a.component_type);
        if (auto ok = check(v, i, c, ""); !ok) return tl::unexpected(ok.error());
        out[i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] = v;
      }
    }
  }
  const tinygltf::Accessor& src = m.accessors[static_cast<std::size_t>(index)];
  if (!src.sparse.isSparse) return out;
  // Sparse: count indices (unsigned byte, short or int, strictly increasing, below count), then as
  // many values of the accessor's own type, both tightly packed.
  const auto& sp = src.sparse;
  const std::string swhere = where + ": sparse";
  if (sp.count < 1 || static_cast<std::size_t>(sp.count) > a.count) {
    return fail(swhere + ".count: " + std::to_string(sp.count) + " is not from 1 to the accessor's count " + std::to_string(a.count));
  }
  const int isize = component_size(sp.indices.componentType);
  if (sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    return fail(swhere + ".indices.componentType: expected unsigned byte, short or int, found " + std::to_string(sp.indices.componentType));
  }
  const auto n = static_cast<std::size_t>(sp.count);
  const std::size_t element = static_cast<std::size_t>(comps * csize);
  auto indices = view_bytes(m, sp.indices.bufferView, static_cast<std::size_t>(std::max(0, sp.indices.byteOffset)), n * static_cast<std::size_t>(isize),
                            swhere + ".indices");
  if (!indices) return tl::unexpected(indices.error());
  auto values = view_bytes(m, sp.values.bufferView, static_cast<std::size_t>(std::max(0, sp.values.byteOffset)), n * element, swhere + ".values");
  if (!values) return tl::unexpected(values.error());
  std::size_t previous = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = decode_unsigned(*indices + k * static_cast<std::size_t>(isize), isize);
    if (i >= a.count || (k > 0 && i <= previous)) {
      return fail(swhere + ".indices: index " + std::to_string(k) + " is " + std::to_string(i) +
                  (i >= a.count ? ", past the accessor's " + std::to_string(a.count) + " elements" : ", not above the one before (glTF requires strictly increasing indices)"));
    }
    previous = i;
    for (int c = 0; c < comps; ++c) {
      const double v = decode_component(*values + k * element + static_cast<std::size_t>(c * csize), a.component_type);
      if (auto ok = check(v, k, c, "sparse value "); !ok) return tl::unexpected(ok.error());
      out[i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] = v;
    }
  }
  return out;
}

// Reads an accessor of unsigned integers (joint indices, vertex indices): unsigned byte or short,
// and unsigned int where allow_int.
Result<std::vector<std::uint32_t>> read_unsigned_accessor(const Model& m, int index, int want_type, bool allow_int) {
  const std::string where = "accessor " + std::to_string(index);
  if (index >= 0 && index < static_cast<int>(m.accessors.size()) && m.accessors[static_cast<std::size_t>(index)].sparse.isSparse) {
    return fail(where + ": sparse accessors are not supported for indices and joints");
  }
  auto bytes = accessor_bytes(m, index, want_type, [&](int t, bool normalized) {
    if (!normalized && (t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                        (allow_int && t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))) {
      return std::string();
    }
    return "expected unsigned byte" + std::string(allow_int ? ", unsigned short or unsigned int" : " or unsigned short") +
           " components (not normalized), found component type " + std::to_string(t) + (normalized ? " normalized" : "");
  });
  if (!bytes) return tl::unexpected(bytes.error());
  const AccessorBytes& a = *bytes;
  std::vector<std::uint32_t> out(a.count * static_cast<std::size_t>(a.components), 0);
  if (a.base == nullptr) return out;
  for (std::size_t i = 0; i < a.count; ++i) {
    for (int c = 0; c < a.components; ++c) {
      out[i * static_cast<std::size_t>(a.components) + static_cast<std::size_t>(c)] =
          decode_unsigned(a.base + i * a.stride + static_cast<std::size_t>(c * a.component_size), a.component_size);
    }
  }
  return out;
}

int morph_target_count(const Model& m, const tinygltf::Node& node) {
  if (!node.weights.empty()) return static_cast<int>(node.weights.size());
  if (node.mesh >= 0 && node.mesh < static_cast<int>(m.meshes.size())) {
    const auto& mesh = m.meshes[static_cast<std::size_t>(node.mesh)];
    if (!mesh.weights.empty()) return static_cast<int>(mesh.weights.size());
    if (!mesh.primitives.empty()) return static_cast<int>(mesh.primitives[0].targets.size());
  }
  return 0;
}

// The accessor of a primitive's (or morph target's) attribute, or -1.
int attribute_accessor(const std::map<std::string, int>& attributes, const std::string& name) {
  auto it = attributes.find(name);
  return it == attributes.end() ? -1 : it->second;
}

// A VEC3 accessor with one element per vertex (normals, morph displacements), as floats.
Result<std::vector<float>> read_vertex_vec3s(const Model& m, int accessor, std::size_t vertices, const std::string& field) {
  auto values = read_accessor(m, accessor, TINYGLTF_TYPE_VEC3, true);
  if (!values) return tl::unexpected(values.error().within(field));
  if (values->size() != 3 * vertices) {
    return fail(field + ": accessor " + std::to_string(accessor) + " has " + std::to_string(values->size() / 3) + " elements for " +
                std::to_string(vertices) + " vertices");
  }
  return std::vector<float>(values->begin(), values->end());
}

// A primitive's vertex indices, each checked against the vertex count (none: empty).
Result<std::vector<std::uint32_t>> read_vertex_indices(const Model& m, const tinygltf::Primitive& prim, std::size_t vertices, const std::string& at) {
  if (prim.indices < 0) return std::vector<std::uint32_t>();
  auto indices = read_unsigned_accessor(m, prim.indices, TINYGLTF_TYPE_SCALAR, true);
  if (!indices) return tl::unexpected(indices.error().within(at + ".indices"));
  for (std::size_t i = 0; i < indices->size(); ++i) {
    if ((*indices)[i] >= vertices) {
      return fail(at + ".indices: accessor " + std::to_string(prim.indices) + " element " + std::to_string(i) + " is vertex " +
                  std::to_string((*indices)[i]) + " of " + std::to_string(vertices));
    }
  }
  return indices;
}

// Skins and the mesh primitives of skinned nodes, as the file has them: what they mean (joint
// indices within the skin, weights that sum to 1, invertible bind matrices) is checked by the
// skeleton module, which knows what it needs; here only the accessors' shapes and bytes.
Status convert_skins(const Model& m, GltfAnimations& out) {
  const int nodes = static_cast<int>(m.nodes.size());
  for (std::size_t s = 0; s < m.skins.size(); ++s) {
    const tinygltf::Skin& src = m.skins[s];
    const std::string at = "skins[" + std::to_string(s) + "]";
    GltfSkin skin;
    skin.name = src.name;
    skin.skeleton = src.skeleton;
    if (src.skeleton < -1 || src.skeleton >= nodes) return fail(at + ".skeleton: node " + std::to_string(src.skeleton) + " does not exist");
    if (src.joints.empty()) return fail(at + ".joints: a skin needs at least one joint");
    for (std::size_t j = 0; j < src.joints.size(); ++j) {
      if (src.joints[j] < 0 || src.joints[j] >= nodes) {
        return fail(at + ".joints[" + std::to_string(j) + "]: node " + std::to_string(src.joints[j]) + " does not exist");
      }
    }
    skin.joints = src.joints;
    skin.inverse_bind_accessor = src.inverseBindMatrices;
    skin.inverse_bind.assign(src.joints.size(), Mat4(1.0));
    if (src.inverseBindMatrices >= 0) {
      auto ibm = read_accessor(m, src.inverseBindMatrices, TINYGLTF_TYPE_MAT4, false);
      if (!ibm) return tl::unexpected(ibm.error().within(at + ".inverseBindMatrices"));
      if (ibm->size() != 16 * src.joints.size()) {
        return fail(at + ".inverseBindMatrices: accessor " + std::to_string(src.inverseBindMatrices) + " has " +
                    std::to_string(ibm->size() / 16) + " matrices for " + std::to_string(src.joints.size()) + " joints");
      }
      for (std::size_t j = 0; j < src.joints.size(); ++j) {
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) skin.inverse_bind[j][c][r] = (*ibm)[16 * j + static_cast<std::size_t>(4 * c + r)];
      }
    }
    out.skins.push_back(std::move(skin));
  }
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const tinygltf::Node& node = m.nodes[n];
    if (node.skin < 0 || node.mesh < 0) continue;
    const std::string nat = "nodes[" + std::to_string(n) + "]";
    if (node.skin >= static_cast<int>(m.skins.size())) return fail(nat + ".skin: skin " + std::to_string(node.skin) + " does not exist");
    if (node.mesh >= static_cast<int>(m.meshes.size())) return fail(nat + ".mesh: mesh " + std::to_string(node.mesh) + " does not exist");
    const tinygltf::Mesh& mesh = m.meshes[static_cast<std::size_t>(node.mesh)];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      const std::string at = "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) + "]";
      GltfSkinnedPrimitive out_prim;
      out_prim.node = static_cast<int>(n);
      out_prim.mesh = node.mesh;
      out_prim.primitive = static_cast<int>(p);
      out_prim.skin = node.skin;
      out_prim.name = mesh.name;
      out_prim.mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      const auto attribute = [&](const std::string& name) { return attribute_accessor(prim.attributes, name); };
      const int position = attribute("POSITION");
      if (position < 0) return fail(at + ".attributes: a skinned primitive needs POSITION");
      auto positions = read_accessor(m, position, TINYGLTF_TYPE_VEC3, false);
      if (!positions) return tl::unexpected(positions.error().within(at + ".attributes.POSITION"));
      out_prim.positions.assign(positions->begin(), positions->end());
      const std::size_t vertices = positions->size() / 3;
      if (const int normal = attribute("NORMAL"); normal >= 0) {
        auto normals = read_vertex_vec3s(m, normal, vertices, at + ".attributes.NORMAL");
        if (!normals) return tl::unexpected(normals.error());
        out_prim.normals = std::move(*normals);
      }
      for (int set = 0;; ++set) {
        const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
        const int ja = attribute(jn), wa = attribute(wn);
        if (ja < 0 && wa < 0) break;
        if (ja < 0 || wa < 0) return fail(at + ".attributes: " + (ja < 0 ? wn + " without " + jn : jn + " without " + wn));
        auto joints = read_unsigned_accessor(m, ja, TINYGLTF_TYPE_VEC4, false);
        if (!joints) return tl::unexpected(joints.error().within(at + ".attributes." + jn));
        auto weights = read_accessor(m, wa, TINYGLTF_TYPE_VEC4, true);
        if (!weights) return tl::unexpected(weights.error().within(at + ".attributes." + wn));
        if (joints->size() != 4 * vertices || weights->size() != 4 * vertices) {
          const bool j_bad = joints->size() != 4 * vertices;
          return fail(at + ".attributes." + (j_bad ? jn : wn) + ": accessor " + std::to_string(j_bad ? ja : wa) + " has " +
                      std::to_string((j_bad ? joints->size() : weights->size()) / 4) + " elements for " +
                      std::to_string(vertices) + " vertices");
        }
        out_prim.joint_sets.push_back(std::move(*joints));
        out_prim.weight_sets.push_back(std::vector<float>(weights->begin(), weights->end()));
        out_prim.joints_accessors.push_back(ja);
        out_prim.weights_accessors.push_back(wa);
      }
      auto indices = read_vertex_indices(m, prim, vertices, at);
      if (!indices) return tl::unexpected(indices.error());
      out_prim.indices = std::move(*indices);
      out.skinned_primitives.push_back(std::move(out_prim));
    }
  }
  return {};
}

// Mesh primitives with morph targets: their vertices, indices and every target's displacements,
// checked against the vertex count; target names from mesh.extras.targetNames.
Status convert_morphs(const Model& m, GltfAnimations& out) {
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
    const tinygltf::Mesh& mesh = m.meshes[mi];
    const std::string mat = "meshes[" + std::to_string(mi) + "]";
    std::vector<std::string> names;
    if (mesh.extras.Has("targetNames")) {
      const tinygltf::Value& list = mesh.extras.Get("targetNames");
      if (!list.IsArray()) return fail(mat + ".extras.targetNames: expected an array of strings");
      for (std::size_t k = 0; k < list.ArrayLen(); ++k) {
        if (!list.Get(static_cast<int>(k)).IsString()) return fail(mat + ".extras.targetNames[" + std::to_string(k) + "]: expected a string");
        names.push_back(list.Get(static_cast<int>(k)).Get<std::string>());
      }
    }
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      if (prim.targets.empty()) continue;
      const std::string at = mat + ".primitives[" + std::to_string(p) + "]";
      if (prim.targets.size() != mesh.primitives[0].targets.size()) {
        return fail(at + ".targets: " + std::to_string(prim.targets.size()) + " targets, where primitive 0 has " +
                    std::to_string(mesh.primitives[0].targets.size()) + " (glTF requires the same number)");
      }
      if (!names.empty() && names.size() != prim.targets.size()) {
        return fail(mat + ".extras.targetNames: " + std::to_string(names.size()) + " names for " + std::to_string(prim.targets.size()) + " targets");
      }
      if (!mesh.weights.empty() && mesh.weights.size() != prim.targets.size()) {
        return fail(mat + ".weights: " + std::to_string(mesh.weights.size()) + " weights for " + std::to_string(prim.targets.size()) + " targets");
      }
      GltfMorphPrimitive out_prim;
      out_prim.mesh = static_cast<int>(mi);
      out_prim.primitive = static_cast<int>(p);
      out_prim.mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      out_prim.name = mesh.name;
      out_prim.target_names = names;
      out_prim.weights = mesh.weights;
      const int position = attribute_accessor(prim.attributes, "POSITION");
      if (position < 0) return fail(at + ".attributes: a primitive with morph targets needs POSITION");
      auto positions = read_accessor(m, position, TINYGLTF_TYPE_VEC3, false);
      if (!positions) return tl::unexpected(positions.error().within(at + ".attributes.POSITION"));
      out_prim.positions.assign(positions->begin(), positions->end());
      const std::size_t vertices = positions->size() / 3;
      const auto vec3s = [&](int accessor, const std::string& field) { return read_vertex_vec3s(m, accessor, vertices, field); };
      if (const int normal = attribute_accessor(prim.attributes, "NORMAL"); normal >= 0) {
        auto normals = vec3s(normal, at + ".attributes.NORMAL");
        if (!normals) return tl::unexpected(normals.error());
        out_prim.normals = std::move(*normals);
      }
      bool any_normals = false;
      for (const auto& target : prim.targets) any_normals = any_normals || attribute_accessor(target, "NORMAL") >= 0;
      // Every target is expanded to a displacement per vertex: refuse what cannot be meant.
      if (prim.targets.size() * vertices * (any_normals ? 6 : 3) > (std::size_t{1} << 27)) {
        return fail(at + ".targets: " + std::to_string(prim.targets.size()) + " targets of " + std::to_string(vertices) +
                    " vertices is absurd (at most 2^27 displacement values)");
      }
      for (std::size_t t = 0; t < prim.targets.size(); ++t) {
        const std::string tat = at + ".targets[" + std::to_string(t) + "]";
        const int tp = attribute_accessor(prim.targets[t], "POSITION"), tn = attribute_accessor(prim.targets[t], "NORMAL");
        std::vector<float> dp(3 * vertices, 0.0F), dn;
        if (tp >= 0) {
          auto d = vec3s(tp, tat + ".POSITION");
          if (!d) return tl::unexpected(d.error());
          dp = std::move(*d);
        }
        if (any_normals) {
          dn.assign(3 * vertices, 0.0F);
          if (tn >= 0) {
            auto d = vec3s(tn, tat + ".NORMAL");
            if (!d) return tl::unexpected(d.error());
            dn = std::move(*d);
          }
          out_prim.normal_targets.push_back(std::move(dn));
        }
        out_prim.position_targets.push_back(std::move(dp));
      }
      auto indices = read_vertex_indices(m, prim, vertices, at);
      if (!indices) return tl::unexpected(indices.error());
      out_prim.indices = std::move(*indices);
      out.morph_primitives.push_back(std::move(out_prim));
    }
  }
  return {};
}

Result<GltfAnimations> convert(const Model& m) {
  GltfAnimations out;
  const std::size_t n = m.nodes.size();
  out.nodes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const tinygltf::Node& src = m.nodes[i];
    GltfNode& node = out.nodes[i];
    node.index = static_cast<int>(i);
    node.name = src.name;
    if (src.matrix.size() == 16) {
      Mat4 mat;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) mat[c][r] = src.matrix[static_cast<std::size_t>(c * 4 + r)];
      Vec3 skew;
      Vec4 perspective;
      if (!glm::decompose(mat, node.scale, node.rotation, node.translation, skew, perspective)) {
        return fail("nodes[" + std::to_string(i) + "].matrix: not a translation-rotation-scale matrix");
      }
    }
    if (src.translation.size() == 3) node.translation = Vec3(src.translation[0], src.translation[1], src.translation[2]);
    if (src.rotation.size() == 4) node.rotation = from_xyzw(src.rotation[0], src.rotation[1], src.rotation[2], src.rotation[3]);
    if (src.scale.size() == 3) node.scale = Vec3(src.scale[0], src.scale[1], src.scale[2]);
    const int targets = morph_target_count(m, src);
    if (!src.weights.empty()) {
      node.weights = src.weights;
    } else if (src.mesh >= 0 && src.mesh < static_cast<int>(m.meshes.size()) && !m.meshes[static_cast<std::size_t>(src.mesh)].weights.empty()) {
      node.weights = m.meshes[static_cast<std::size_t>(src.mesh)].weights;
    } else {
      node.weights.assign(static_cast<std::size_t>(targets), 0.0);
    }
    for (int child : src.children) {
      if (child < 0 || child >= static_cast<int>(n)) {
        return fail("nodes[" + std::to_string(i) + "].children: node " + std::to_string(child) + " does not exist");
      }
      out.nodes[static_cast<std::size_t>(child)].parent = static_cast<int>(i);
    }
  }

  for (std::size_t a = 0; a < m.animations.size(); ++a) {
    const tinygltf::Animation& anim = m.animations[a];
    const std::string at = "animations[" + std::to_string(a) + "]";
    RawClip clip;
    clip.name = anim.name.empty() ? "animation " + std::to_string(a) : anim.name;
    for (std::size_t c = 0; c < anim.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = anim.channels[c];
      const std::string cat = at + ".channels[" + std::to_string(c) + "]";
      if (ch.target_node < 0) {
        out.warnings.push_back(cat + ": no target node (an extension's target?), skipped");
        continue;
      }
      if (ch.target_node >= static_cast<int>(n)) return fail(cat + ": target node " + std::to_string(ch.target_node) + " does not exist");
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size())) {
        return fail(cat + ": sampler " + std::to_string(ch.sampler) + " does not exist");
      }
      const tinygltf::AnimationSampler& sampler = anim.samplers[static_cast<std::size_t>(ch.sampler)];
      const std::string sat = at + ".samplers[" + std::to_string(ch.sampler) + "]";
      RawChannel channel;
      channel.target = Target{out.nodes[static_cast<std::size_t>(ch.target_node)].name, ch.target_node, ch.target_path};
      int want = TINYGLTF_TYPE_VEC3;
      if (ch.target_path == "translation") {
        channel.track.type = ValueType::Vec3;
      } else if (ch.target_path == "rotation") {
        channel.track.type = ValueType::Rotation;
        want = TINYGLTF_TYPE_VEC4;
      } else if (ch.target_path == "scale") {
        channel.track.type = ValueType::Scale;
      } else if (ch.target_path == "weights") {
        channel.track.type = ValueType::Weights;
        want = TINYGLTF_TYPE_SCALAR;
      } else {
        return fail(cat + ".target.path: expected translation, rotation, scale or weights, found \"" + ch.target_path + "\"");
      }
      Interpolation mode = Interpolation::Linear;
      if (sampler.interpolation == "STEP") mode = Interpolation::Step;
      else if (sampler.interpolation == "CUBICSPLINE") mode = Interpolation::CubicSpline;
      else if (sampler.interpolation != "LINEAR" && !sampler.interpolation.empty()) {
        return fail(sat + ".interpolation: expected LINEAR, STEP or CUBICSPLINE, found \"" + sampler.interpolation + "\"");
      }
      auto input = read_accessor(m, sampler.input, TINYGLTF_TYPE_SCALAR, false);
      if (!input) return tl::unexpected(input.error().within(sat + ": input"));
      auto output = read_accessor(m, sampler.output, want, ch.target_path == "rotation" || ch.target_path == "weights");
      if (!output) return tl::unexpected(output.error().within(sat + ": output"));
      const std::size_t keys = input->size();
      if (keys == 0) return fail(sat + ": input accessor " + std::to_string(sampler.input) + " has no keys");
      const std::size_t per_key = mode == Interpolation::CubicSpline ? 3 : 1;
      std::size_t comps = static_cast<std::size_t>(type_components(want));
      if (ch.target_path == "weights") {
        if (output->size() % (keys * per_key) != 0) {
          return fail(sat + ": output accessor " + std::to_string(sampler.output) + " has " + std::to_string(output->size()) +
                      " values, not a multiple of " + std::to_string(keys * per_key) + " (keys x " +
                      (per_key == 3 ? "3 x " : "") + "morph targets)");
        }
        comps = output->size() / (keys * per_key);
        channel.track.components = static_cast<int>(comps);
      }
      if (output->size() != keys * per_key * comps) {
        return fail(sat + ": output accessor " + std::to_string(sampler.output) + " has " +
                    std::to_string(output->size() / comps) + " elements for " + std::to_string(keys) + " keys (expected " +
                    std::to_string(keys * per_key) + ")");
      }
      for (std::size_t k = 0; k < keys; ++k) {
        RawKey key;
        key.time = (*input)[k];
        key.interpolation = mode;
        const double* o = output->data() + k * per_key * comps;
        if (mode == Interpolation::CubicSpline) {
          key.in_tangent.assign(o, o + comps);
          key.value.assign(o + comps, o + 2 * comps);
          key.out_tangent.assign(o + 2 * comps, o + 3 * comps);
        } else {
          key.value.assign(o, o + comps);
        }
        if (k > 0 && !(key.time > channel.track.keys.back().time)) {
          return fail(sat + ": input accessor " + std::to_string(sampler.input) + ": key " + std::to_string(k) + " time " +
                      to_text(key.time) + " s does not increase (glTF requires strictly increasing times)");
        }
        channel.track.keys.push_back(std::move(key));
      }
      if (auto built = Track::build(channel.track); !built) {
        return tl::unexpected(built.error().within(sat + " (input accessor " + std::to_string(sampler.input) + ", output accessor " +
                                                   std::to_string(sampler.output) + ")"));
      }
      clip.channels.push_back(std::move(channel));
    }
    out.clips.push_back(std::move(clip));
  }
  if (auto skins = convert_skins(m, out); !skins) return tl::unexpected(skins.error());
  if (auto morphs = convert_morphs(m, out); !morphs) return tl::unexpected(morphs.error());
  return out;
}

bool skip_images(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

struct MemoryFiles {
  const std::map<std::string, std::vector<std::uint8_t>>* files;
};

bool memory_exists(const std::string& path, void* user) {
  const auto* mem = static_cast<MemoryFiles*>(user);
  return mem->files->count(path) > 0;
}
std::string memory_expand(const std::string& path, void*) { return path; }
bool memory_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto* mem = static_cast<MemoryFiles*>(user);
  auto it = mem->files->find(path);
  if (it == mem->files->end()) {
    if (err) *err += "file not given: " + path + "\n";
    return false;
  }
  out->assign(it->second.begin(), it->second.end());
  return true;
}
bool memory_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                                                 [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

std::string first_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

Result<GltfAnimations> read_gltf(const std::string& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_images, nullptr);
  Model model;
  std::string err, warn;
  const bool ok = ends_with(path, ".glb") ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                          : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) return fail(path + ": " + (err.empty() ? "not a glTF 2.0 file" : first_line(err)));
  auto out = convert(model);
  if (!out) return tl::unexpected(out.error().within(path));
  return out;
}

Result<GltfAnimations> read_gltf_from_memory(const std::string& name, std::span<const std::uint8_t> bytes,
                                             const std::map<std::string, std::vector<std::uint8_t>>& files) {
  if (bytes.size() > 0x7fffffffu) return fail(name + ": larger than 2 GiB");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_images, nullptr);
  MemoryFiles mem{&files};
  loader.SetFsCallbacks(tinygltf::FsCallbacks{memory_exists, memory_expand, memory_read, memory_write, &mem});
  Model model;
  std::string err, warn;
  const auto length = static_cast<unsigned int>(bytes.size());
  const bool ok = ends_with(name, ".glb")
                      ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), length, "")
                      : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()), length, "");
  if (!ok) return fail(name + ": " + (err.empty() ? "not a glTF 2.0 file" : first_line(err)));
  auto out = convert(model);
  if (!out) return tl::unexpected(out.error().within(name));
  return out;
}

Result<std::vector<NodeSamples>> sample_nodes(const GltfAnimations& file, std::span<const double> times) {
  std::vector<Clip> clips;
  for (const RawClip& raw : file.clips) {
    auto clip = Clip::build(raw);
    if (!clip) return tl::unexpected(clip.error().within("clip " + raw.name));
    clips.push_back(std::move(*clip));
  }
  std::set<int> animated;
  std::set<int> weighted;
  for (const Clip& clip : clips) {
    for (std::size_t i = 0; i < clip.track_count(); ++i) {
      const int node = clip.target(i).node_index;
      if (node < 0 || node >= static_cast<int>(file.nodes.size())) continue;
      animated.insert(node);
      if (clip.target(i).property == "weights") weighted.insert(node);
    }
  }
  std::vector<NodeSamples> out;
  std::vector<int> slot(file.nodes.size(), -1);
  for (int node : animated) {
    slot[static_cast<std::size_t>(node)] = static_cast<int>(out.size());
    NodeSamples s;
    s.node = node;
    s.name = file.nodes[static_cast<std::size_t>(node)].name;
    s.has_weights = weighted.count(node) > 0;
    out.push_back(std::move(s));
  }
  std::vector<float> values;
  for (double t : times) {
    for (NodeSamples& s : out) {
      const GltfNode& rest = file.nodes[static_cast<std::size_t>(s.node)];
      s.poses.push_back(NodePose{rest.translation, rest.rotation, rest.scale, rest.weights});
    }
    for (const Clip& clip : clips) {
      values.assign(clip.value_count(), 0.0F);
      clip.sample(t, values);
      for (std::size_t i = 0; i < clip.track_count(); ++i) {
        const Target& target = clip.target(i);
        if (target.node_index < 0 || target.node_index >= static_cast<int>(slot.size())) continue;
        NodePose& pose = out[static_cast<std::size_t>(slot[static_cast<std::size_t>(target.node_index)])].poses.back();
        const float* v = &values[clip.offset(i)];
        if (target.property == "translation") pose.translation = Vec3(v[0], v[1], v[2]);
        else if (target.property == "rotation") pose.rotation = from_xyzw(v[0], v[1], v[2], v[3]);
        else if (target.property == "scale") pose.scale = Vec3(v[0], v[1], v[2]);
        else if (target.property == "weights") pose.weights.assign(v, v + clip.track(i).components());
      }
    }
  }
  return out;
}

namespace {

// Appends floats to the one buffer and makes an accessor over them.
struct BufferBuilder {
  Model& model;
  std::vector<unsigned char>& data() { return model.buffers[0].data; }

  // An accessor over raw values of any component type (indices, joints), without bounds.
  template <class T>
  int add_raw(const std::vector<T>& values, int component_type, int type) {
    auto& d = data();
    while (d.size() % 4 != 0) d.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = d.size();
    view.byteLength = values.size() * sizeof(T);
    const std::size_t at = d.size();
    d.resize(at + values.size() * sizeof(T));
    std::memcpy(d.data() + at, values.data(), values.size() * sizeof(T));
    model.bufferViews.push_back(view);
    tinygltf::Accessor acc;
    acc.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    acc.componentType = component_type;
    acc.type = type;
    acc.count = values.size() / static_cast<std::size_t>(type_components(type));
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
  }

  int add(const std::vector<float>& values, int type, bool with_bounds) {
    auto& d = data();
    while (d.size() % 4 != 0) d.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = d.size();
    view.byteLength = values.size() * 4;
    const std::size_t at = d.size();
    d.resize(at + values.size() * 4);
    std::memcpy(d.data() + at, values.data(), values.size() * 4);
    model.bufferViews.push_back(view);
    tinygltf::Accessor acc;
    acc.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.type = type;
    const int comps = type_components(type);
    acc.count = values.size() / static_cast<std::size_t>(comps);
    if (with_bounds) {
      acc.minValues.assign(static_cast<std::size_t>(comps), 1e300);
      acc.maxValues.assign(static_cast<std::size_t>(comps), -1e300);
      for (std::size_t i = 0; i < values.size(); ++i) {
        auto& lo = acc.minValues[i % static_cast<std::size_t>(comps)];
        auto& hi = acc.maxValues[i % static_cast<std::size_t>(comps)];
        lo = std::min(lo, static_cast<double>(values[i]));
        hi = std::max(hi, static_cast<double>(values[i]));
      }
    }
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
  }
};

// A track as glTF sampler data: key times, output values, and the glTF interpolation.
struct SamplerData {
  std::vector<float> input;
  std::vector<float> output;
  std::string interpolation;
};

SamplerData export_track(const Track& track, double fps) {
  SamplerData out;
  const int C = track.components();
  const std::size_t segments = track.segment_count();
  const auto times = track.key_times();
  bool all_step = true, all_linear = true, all_cubic = true;
  for (std::size_t s = 0; s < segments; ++s) {
    if (times[s + 1] == times[s]) continue;  // a jump: handled by dropping the earlier key
    const auto kind = track.segment_kind(s);
    const bool eased = track.segment_easing(s) != Ease::Linear;
    all_step &= kind == Track::Kind::Constant;
    all_linear &= !eased && (kind == Track::Kind::Linear || kind == Track::Kind::Slerp);
    all_cubic &= !eased && (kind == Track::Kind::Cubic || (kind == Track::Kind::Linear && track.type() != ValueType::Rotation));
  }
  std::vector<float> value(static_cast<std::size_t>(C));
  const auto push_key = [&](std::size_t k) {
    // The value arriving at key k from its segment (the key's own value), sampled exactly.
    track.sample(times[k], value);
    out.input.push_back(static_cast<float>(times[k]));
  };
  if (segments == 0 || all_step || all_linear) {
    out.interpolation = segments > 0 && all_step ? "STEP" : "LINEAR";
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (k + 1 < times.size() && times[k + 1] == times[k]) continue;
      push_key(k);
      out.output.insert(out.output.end(), value.begin(), value.end());
    }
    return out;
  }
  if (all_cubic) {
    out.interpolation = "CUBICSPLINE";
    for (std::size_t k = 0; k < times.size(); ++k) {
      push_key(k);
      // in-tangent, value, out-tangent per key (per second): from the Bernstein controls,
      // m0 = 3 (p1 - p0) / dt, m1 = 3 (p3 - p2) / dt; linear segments have the chord slope.
      for (int c = 0; c < C; ++c) {
        float in = 0.0F;
        if (k > 0) {
          const auto p = track.segment_controls(k - 1, c);
          const float dt = static_cast<float>(times[k] - times[k - 1]);
          in = track.segment_kind(k - 1) == Track::Kind::Linear ? (p[3] - p[0]) / dt : 3.0F * (p[3] - p[2]) / dt;
        }
        out.output.push_back(in);
      }
      out.output.insert(out.output.end(), value.begin(), value.end());
      for (int c = 0; c < C; ++c) {
        float o = 0.0F;
        if (k < segments) {
          const auto p = track.segment_controls(k, c);
          const float dt = static_cast<float>(times[k + 1] - times[k]);
          o = track.segment_kind(k) == Track::Kind::Linear ? (p[3] - p[0]) / dt : 3.0F * (p[1] - p[0]) / dt;
        }
        out.output.push_back(o);
      }
    }
    return out;
  }
  // Bake: every key time plus a grid at fps, LINEAR between, and more samples wherever the line
  // between two samples misses the track's middle value by more than 1e-4 of its range (an elastic
  // ease, say), up to 64 extra samples per grid step.
  out.interpolation = "LINEAR";
  std::vector<double> grid;
  const double t0 = times.front(), t1 = times.back();
  const double step = 1.0 / std::max(1.0, fps);
  for (double t = t0; t < t1; t += step) grid.push_back(t);
  for (double t : times) grid.push_back(t);
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end(), [](double a, double b) { return std::abs(a - b) < 1e-6; }), grid.end());
  std::vector<float> a(static_cast<std::size_t>(C)), b(a), m(a);
  float lo = 1e30F, hi = -1e30F;
  for (double t : grid) {
    track.sample(t, a);
    for (float x : a) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  const double tol = 1e-4 * std::max(1.0, static_cast<double>(hi - lo));
  std::vector<double> fine;
  const std::function<void(double, double, int)> refine = [&](double ta, double tb, int depth) {
    track.sample(ta, a);
    track.sample(tb, b);
    track.sample(0.5 * (ta + tb), m);
    double err = 0.0;
    for (int c = 0; c < C; ++c) err = std::max(err, std::abs(0.5 * (a[c] + b[c]) - m[c]));
    if (err > tol && depth < 6) {
      refine(ta, 0.5 * (ta + tb), depth + 1);
      fine.push_back(0.5 * (ta + tb));
      refine(0.5 * (ta + tb), tb, depth + 1);
    }
  };
  for (std::size_t i = 0; i < grid.size(); ++i) {
    fine.push_back(grid[i]);
    if (i + 1 < grid.size()) refine(grid[i], grid[i + 1], 0);
  }
  for (double t : fine) {
    track.sample(t, value);
    out.input.push_back(static_cast<float>(t));
    out.output.insert(out.output.end(), value.begin(), value.end());
  }
  return out;
}

// The clips as glTF animations, each channel on the node node_of(target) gives (-1: skipped).
void add_animations(Model& model, BufferBuilder& buffers, std::span<const Clip> built, const GltfExportOptions& options,
                    std::vector<std::string>* warnings, std::map<std::string, int>& weights_of,
                    const std::function<int(const Target&)>& node_of) {
  for (std::size_t i = 0; i < built.size(); ++i) {
    const Clip& clip = built[i];
    tinygltf::Animation anim;
    anim.name = clip.name();
    for (std::size_t t = 0; t < clip.track_count(); ++t) {
      const Target& target = clip.target(t);
      const std::string& p = target.property;
      if (p != "translation" && p != "rotation" && p != "scale" && p != "weights") {
        if (warnings) warnings->push_back("clip " + clip.name() + ": " + target.node + "/" + p + " is not a glTF node property, skipped");
        continue;
      }
      const std::string name = target.node.empty() ? "node " + std::to_string(target.node_index) : target.node;
      const Track& track = clip.track(t);
      const bool shape_ok = (p == "rotation" && track.type() == ValueType::Rotation) ||
                            ((p == "translation" || p == "scale") && track.components() == 3) ||
                            (p == "weights" && track.components() == weights_of[name]);
      if (!shape_ok) {
        if (warnings) warnings->push_back("clip " + clip.name() + ": " + name + "/" + p + " has the wrong type for glTF, skipped");
        continue;
      }
      if (warnings && (track.before() != Extrapolation::Clamp || track.after() != Extrapolation::Clamp)) {
        warnings->push_back("clip " + clip.name() + ": " + name + "/" + p + ": glTF clamps outside the keys; " +
                            "the extrapolation is not exported");
      }
      const SamplerData data = export_track(track, options.bake_fps);
      tinygltf::AnimationSampler sampler;
      sampler.input = buffers.add(data.input, TINYGLTF_TYPE_SCALAR, true);
      sampler.output = buffers.add(data.output, p == "weights" ? TINYGLTF_TYPE_SCALAR
                                                : (p == "rotation" ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3), false);
      sampler.interpolation = data.interpolation;
      anim.samplers.push_back(sampler);
      tinygltf::AnimationChannel channel;
      channel.sampler = static_cast<int>(anim.samplers.size() - 1);
      channel.target_node = node_of(target);
      if (channel.target_node < 0) {
        if (warnings) warnings->push_back("clip " + clip.name() + ": " + name + "/" + p + " targets no node of the file, skipped");
        anim.samplers.pop_back();
        continue;
      }
      channel.target_path = p;
      anim.channels.push_back(channel);
    }
    if (!anim.channels.empty()) model.animations.push_back(anim);
  }
}

}  // namespace

Result<std::string> gltf_bytes(std::span<const RawClip> clips, const GltfExportOptions& options,
                               std::vector<std::string>* warnings) {
  Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Kinema";
  model.buffers.resize(1);
  BufferBuilder buffers{model};
  std::map<std::string, int> node_of;
  std::map<std::string, int> weights_of;  // node name -> morph target count
  std::vector<Clip> built;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    auto clip = Clip::build(clips[i]);
    if (!clip) return tl::unexpected(clip.error().within("clip " + clips[i].name));
    for (std::size_t t = 0; t < clip->track_count(); ++t) {
      const Target& target = clip->target(t);
      const std::string& p = target.property;
      if (p != "translation" && p != "rotation" && p != "scale" && p != "weights") continue;
      const std::string name = target.node.empty() ? "node " + std::to_string(target.node_index) : target.node;
      if (!node_of.count(name)) {
        node_of[name] = static_cast<int>(model.nodes.size());
        tinygltf::Node node;
        node.name = name;
        model.nodes.push_back(node);
      }
      if (p == "weights") weights_of[name] = std::max(weights_of[name], clip->track(t).components());
    }
    built.push_back(std::move(*clip));
  }
  // A node with animated weights needs a mesh with that many morph targets: a single triangle
  // whose targets do not move it.
  for (const auto& [name, count] : weights_of) {
    const int positions = buffers.add({0, 0, 0, 1, 0, 0, 0, 1, 0}, TINYGLTF_TYPE_VEC3, true);
    const int zero = buffers.add(std::vector<float>(9, 0.0F), TINYGLTF_TYPE_VEC3, true);
    tinygltf::Mesh mesh;
    mesh.name = name;
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = positions;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    for (int i = 0; i < count; ++i) prim.targets.push_back({{"POSITION", zero}});
    mesh.primitives.push_back(prim);
    mesh.weights.assign(static_cast<std::size_t>(count), 0.0);
    model.meshes.push_back(mesh);
    model.nodes[static_cast<std::size_t>(node_of[name])].mesh = static_cast<int>(model.meshes.size() - 1);
  }
  add_animations(model, buffers, built, options, warnings, weights_of, [&](const Target& target) {
    return node_of[target.node.empty() ? "node " + std::to_string(target.node_index) : target.node];
  });
  tinygltf::Scene scene;
  for (std::size_t i = 0; i < model.nodes.size(); ++i) scene.nodes.push_back(static_cast<int>(i));
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  if (model.buffers[0].data.empty()) model.buffers.clear();
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model, stream, !options.binary, options.binary)) {
    return fail("tinygltf could not write the file");
  }
  return stream.str();
}

Result<std::string> gltf_bytes(const GltfAnimations& file, const GltfExportOptions& options, std::vector<std::string>* warnings) {
  Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Kinema";
  model.buffers.resize(1);
  BufferBuilder buffers{model};
  const int n = static_cast<int>(file.nodes.size());
  // Nodes, in the file's order, with their hierarchy and rest transforms.
  for (const GltfNode& node : file.nodes) {
    tinygltf::Node out;
    out.name = node.name;
    if (node.translation != Vec3(0.0)) out.translation = {node.translation.x, node.translation.y, node.translation.z};
    if (node.rotation != Quat(1.0, 0.0, 0.0, 0.0)) out.rotation = {node.rotation.x, node.rotation.y, node.rotation.z, node.rotation.w};
    if (node.scale != Vec3(1.0)) out.scale = {node.scale.x, node.scale.y, node.scale.z};
    model.nodes.push_back(out);
  }
  for (const GltfNode& node : file.nodes) {
    if (node.parent >= 0 && node.parent < n) model.nodes[static_cast<std::size_t>(node.parent)].children.push_back(node.index);
  }
  // Skins: joints, inverse bind matrices (MAT4), the skeleton root.
  for (const GltfSkin& skin : file.skins) {
    tinygltf::Skin out;
    out.name = skin.name;
    out.joints = skin.joints;
    out.skeleton = skin.skeleton;
    std::vector<float> ibm;
    for (const Mat4& m : skin.inverse_bind) {
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) ibm.push_back(static_cast<float>(m[c][r]));
      }
    }
    if (!ibm.empty()) out.inverseBindMatrices = buffers.add(ibm, TINYGLTF_TYPE_MAT4, false);
    model.skins.push_back(out);
  }
  // Skinned meshes: one glTF mesh per source mesh, its primitives in order.
  std::map<int, int> mesh_of;  // source mesh -> written mesh
  for (const GltfSkinnedPrimitive& prim : file.skinned_primitives) {
    if (!mesh_of.count(prim.mesh)) {
      mesh_of[prim.mesh] = static_cast<int>(model.meshes.size());
      tinygltf::Mesh mesh;
      mesh.name = prim.name;
      model.meshes.push_back(mesh);
    }
    tinygltf::Primitive out;
    out.mode = prim.mode;
    out.attributes["POSITION"] = buffers.add(prim.positions, TINYGLTF_TYPE_VEC3, true);
    if (!prim.normals.empty()) out.attributes["NORMAL"] = buffers.add(prim.normals, TINYGLTF_TYPE_VEC3, false);
    for (std::size_t set = 0; set < prim.joint_sets.size() && set < prim.weight_sets.size(); ++set) {
      std::vector<std::uint16_t> joints;
      for (const std::uint32_t j : prim.joint_sets[set]) {
        if (j > 65535) return fail("meshes " + prim.name + ": joint index " + std::to_string(j) + " does not fit JOINTS_n's unsigned short");
        joints.push_back(static_cast<std::uint16_t>(j));
      }
      out.attributes["JOINTS_" + std::to_string(set)] = buffers.add_raw(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4);
      out.attributes["WEIGHTS_" + std::to_string(set)] = buffers.add(prim.weight_sets[set], TINYGLTF_TYPE_VEC4, false);
    }
    if (!prim.indices.empty()) out.indices = buffers.add_raw(prim.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR);
    model.meshes[static_cast<std::size_t>(mesh_of[prim.mesh])].primitives.push_back(out);
    if (prim.node >= 0 && prim.node < n) {
      model.nodes[static_cast<std::size_t>(prim.node)].mesh = mesh_of[prim.mesh];
      model.nodes[static_cast<std::size_t>(prim.node)].skin = prim.skin;
    }
  }
  // Animations, on the nodes their targets name by index (by name when they have none).
  std::vector<Clip> built;
  for (const RawClip& raw : file.clips) {
    auto clip = Clip::build(raw);
    if (!clip) return tl::unexpected(clip.error().within("clip " + raw.name));
    built.push_back(std::move(*clip));
  }
  std::map<std::string, int> no_morphs;
  add_animations(model, buffers, built, options, warnings, no_morphs, [&](const Target& target) {
    if (target.node_index >= 0 && target.node_index < n) return target.node_index;
    for (int i = 0; i < n; ++i) {
      if (file.nodes[static_cast<std::size_t>(i)].name == target.node) return i;
    }
    return -1;
  });
  tinygltf::Scene scene;
  for (const GltfNode& node : file.nodes) {
    if (node.parent < 0) scene.nodes.push_back(node.index);
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  if (model.buffers[0].data.empty()) model.buffers.clear();
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model, stream, !options.binary, options.binary)) return fail("tinygltf could not write the file");
  return stream.str();
}

namespace {

// Writes what gltf_bytes(what, ...) makes to `path` atomically, binary for .glb; the warnings.
template <class What>
Result<std::vector<std::string>> write_gltf_bytes(const std::string& path, const What& what, const GltfExportOptions& options) {
  std::vector<std::string> warnings;
  GltfExportOptions o = options;
  if (ends_with(path, ".glb")) o.binary = true;
  auto bytes = gltf_bytes(what, o, &warnings);
  if (!bytes) return tl::unexpected(bytes.error().within(path));
  if (auto ok = write_file_atomically(path, *bytes); !ok) return tl::unexpected(ok.error());
  return warnings;
}

}  // namespace

Result<std::vector<std::string>> write_gltf(const std::string& path, const GltfAnimations& file, const GltfExportOptions& options) {
  return write_gltf_bytes(path, file, options);
}

Result<std::vector<std::string>> write_gltf(const std::string& path, std::span<const RawClip> clips,
                                            const GltfExportOptions& options) {
  return write_gltf_bytes(path, clips, options);
}

}  // namespace kinema::anim
