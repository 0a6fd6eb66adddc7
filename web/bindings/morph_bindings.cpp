// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// embind bindings of the morph module: a blend-shape mesh (a glTF primitive's morph targets, the ICT
// face's 53 expressions, say) whose weights JavaScript writes into a Float32Array view and whose
// evaluated positions and normals come back as views, one call and one upload a frame. Views go stale
// when wasm memory grows: ask again after a load.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "kinema/anim/gltf.h"
#include "kinema/morph/blend_shapes.h"
#include "views.h"

namespace kinema::web {
namespace {

template <class T>
emscripten::val view(const std::vector<T>& v) {
  return emscripten::val(emscripten::typed_memory_view(v.size(), v.data()));
}

class MorphMesh {
 public:
  /// A .gltf's sidecar file (a .bin), before load().
  void add_file(const std::string& uri, const emscripten::val& bytes) { files_[uri] = bytes_of(bytes); }
  /// Reads a .gltf or .glb and takes its first primitive with morph targets; '' or the error.
  std::string load(const std::string& name, const emscripten::val& bytes) {
    auto file = anim::read_gltf_from_memory(name, bytes_of(bytes), files_);
    files_.clear();
    if (!file) return file.error().message;
    if (file->morph_primitives.empty()) return name + ": no mesh primitive has morph targets";
    auto raw = morph::blend_shapes_from_gltf(file->morph_primitives.front(), name);
    if (!raw) return raw.error().message;
    auto set = morph::BlendShapeSet::build(*raw);
    if (!set) return name + ": " + set.error().message;
    set_ = std::move(*set);
    weights_.assign(set_.shape_count(), 0.0F);
    positions_.assign(set_.neutral().begin(), set_.neutral().end());
    normals_.assign(3 * set_.vertex_count(), 0.0F);
    set_.evaluate(weights_, positions_, normals_);
    return "";
  }
  int vertex_count() const { return static_cast<int>(set_.vertex_count()); }
  int shape_count() const { return static_cast<int>(set_.shape_count()); }
  std::string shape_name(int i) const { return set_.name(static_cast<std::size_t>(i)); }
  int find(const std::string& name) const { return set_.find(name); }
  /// The weights, one per shape, for JavaScript to write (then evaluate()).
  emscripten::val weights() { return view(weights_); }
  /// Positions (and normals, when asked: recomputed from the triangles, or blended) for the weights.
  void evaluate(bool normals) { set_.evaluate(weights_, positions_, normals ? std::span<float>(normals_) : std::span<float>()); }
  emscripten::val positions() { return view(positions_); }
  emscripten::val normals() { return view(normals_); }
  /// The triangles, three vertex indices each (a Uint32Array for the geometry's index).
  emscripten::val triangles() { return emscripten::val(emscripten::typed_memory_view(set_.triangles().size(), set_.triangles().data())); }

 private:
  std::map<std::string, std::vector<std::uint8_t>> files_;
  morph::BlendShapeSet set_;
  std::vector<float> weights_, positions_, normals_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(kinema_morph) {
  emscripten::class_<MorphMesh>("MorphMesh")
      .constructor<>()
      .function("addFile", &MorphMesh::add_file)
      .function("load", &MorphMesh::load)
      .function("vertexCount", &MorphMesh::vertex_count)
      .function("shapeCount", &MorphMesh::shape_count)
      .function("shapeName", &MorphMesh::shape_name)
      .function("find", &MorphMesh::find)
      .function("weights", &MorphMesh::weights)
      .function("evaluate", &MorphMesh::evaluate)
      .function("positions", &MorphMesh::positions)
      .function("normals", &MorphMesh::normals)
      .function("triangles", &MorphMesh::triangles);
}

}  // namespace kinema::web
