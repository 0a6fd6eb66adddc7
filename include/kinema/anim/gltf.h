// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// glTF 2.0 animation in and out, through tinygltf (Debian's libtinygltf-dev). Import reads every
// animation's channels (translation, rotation, scale, morph-target weights) with STEP, LINEAR and
// CUBICSPLINE samplers into editable clips, and each node's rest pose; export writes clips as a glTF
// file that three.js, Blender and other tools load.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kinema/anim/clip.h"
#include "kinema/core/math.h"
#include "kinema/core/result.h"

namespace kinema::anim {

/// A node of a glTF scene: its place in the hierarchy and its rest (un-animated) local transform.
struct GltfNode {
  int index = 0;
  std::string name;
  int parent = -1;
  Vec3 translation{0.0};              ///< Local, metres.
  Quat rotation{1.0, 0.0, 0.0, 0.0};  ///< Local.
  Vec3 scale{1.0};
  std::vector<double> weights;        ///< Morph-target weights (the node's, else its mesh's, else 0).
};

/// A skin of a glTF file as the file has it (kinema::skeleton validates and builds it).
struct GltfSkin {
  std::string name;
  std::vector<int> joints;         ///< The joints' node indices, in the skin's order.
  int skeleton = -1;               ///< The node the file names as the skeleton's root, -1 for none.
  std::vector<Mat4> inverse_bind;  ///< Per joint: model space to the joint's bind space (identity when absent).
  int inverse_bind_accessor = -1;  ///< The accessor they came from (for error messages), -1 for none.
};

/// A mesh primitive drawn by a skinned node: bind-pose vertices and their joint influences.
struct GltfSkinnedPrimitive {
  int node = 0;       ///< The node that has both the mesh and the skin.
  int mesh = 0;
  int primitive = 0;  ///< Within the mesh.
  int skin = 0;
  int mode = 4;       ///< glTF primitive mode (4: triangles).
  std::string name;   ///< The mesh's name.
  std::vector<float> positions;  ///< x, y, z per vertex, metres, in the skin's bind space.
  std::vector<float> normals;    ///< x, y, z per vertex; empty when the primitive has none.
  std::vector<std::uint32_t> indices;  ///< Vertex indices (checked against the vertex count); empty: none.
  /// JOINTS_n and WEIGHTS_n for n = 0, 1, ...: four per vertex each; joints index the skin's joints,
  /// weights decoded from float or normalised integers (not yet checked or normalised).
  std::vector<std::vector<std::uint32_t>> joint_sets;
  std::vector<std::vector<float>> weight_sets;
  std::vector<int> joints_accessors;   ///< The accessor of each set (for error messages).
  std::vector<int> weights_accessors;
};

/// A mesh primitive with morph targets (blend shapes), as the file has it: the morph module builds
/// its blend-shape sets from these. Sparse target accessors are expanded.
struct GltfMorphPrimitive {
  int mesh = 0;
  int primitive = 0;  ///< Within the mesh.
  int mode = 4;       ///< glTF primitive mode (4: triangles).
  std::string name;   ///< The mesh's name.
  /// mesh.extras.targetNames (three.js's convention), one per target; empty when the file has none.
  std::vector<std::string> target_names;
  std::vector<double> weights;         ///< mesh.weights: the targets' default weights (empty: all 0).
  std::vector<float> positions;        ///< x, y, z per vertex (the mesh's own space, metres).
  std::vector<float> normals;          ///< x, y, z per vertex; empty when the primitive has none.
  std::vector<std::uint32_t> indices;  ///< Vertex indices (checked); empty: none.
  /// Per target: its POSITION displacement, x, y, z per vertex (zeros where the target has none).
  std::vector<std::vector<float>> position_targets;
  /// Per target: its NORMAL displacement, x, y, z per vertex; empty when no target has NORMAL.
  std::vector<std::vector<float>> normal_targets;
};

/// What Kinema takes from a glTF file: the nodes, one clip per animation, the skins, the skinned
/// mesh primitives and the primitives with morph targets.
struct GltfAnimations {
  std::vector<GltfNode> nodes;
  std::vector<RawClip> clips;
  std::vector<GltfSkin> skins;
  std::vector<GltfSkinnedPrimitive> skinned_primitives;
  std::vector<GltfMorphPrimitive> morph_primitives;
  std::vector<std::string> warnings;  ///< What was skipped (a channel without a node, say).
};

/// Reads a .gltf (with its .bin files) or .glb file. Errors start with the file name and name the
/// accessor, sampler or channel at fault: "x.gltf: animations[0].samplers[2]: input accessor 7: ...".
Result<GltfAnimations> read_gltf(const std::string& path);

/// Reads a glTF file from memory (the studio's file picker): `name` is the file's name (".glb" picks
/// the binary form) and `files` holds any other files it refers to, by relative URI.
Result<GltfAnimations> read_gltf_from_memory(const std::string& name, std::span<const std::uint8_t> bytes,
                                             const std::map<std::string, std::vector<std::uint8_t>>& files = {});

/// One node's local transform at one time.
struct NodePose {
  Vec3 translation{0.0};
  Quat rotation{1.0, 0.0, 0.0, 0.0};
  Vec3 scale{1.0};
  std::vector<double> weights;
};

/// Every animated node's local pose at each time.
struct NodeSamples {
  int node = 0;
  std::string name;
  bool has_weights = false;  ///< A weights channel animates this node.
  std::vector<NodePose> poses;  ///< One per time.
};

/// Samples all clips at each time (each clip's time axis starts at 0; glTF's clamping outside the
/// keys): each node animated by any clip starts from its rest pose and takes every channel on it.
Result<std::vector<NodeSamples>> sample_nodes(const GltfAnimations& file, std::span<const double> times);

/// Export options.
struct GltfExportOptions {
  double bake_fps = 60.0;  ///< Rate at which segments glTF cannot express (eased, Bezier F-curves) are sampled.
  bool binary = false;     ///< .glb instead of .gltf with an embedded buffer.
};

/// Writes clips as one glTF file (atomically): a node per animated node name, an animation per clip.
/// translation, rotation, scale and weights tracks are exported: STEP, LINEAR and CUBICSPLINE where
/// they express the track exactly (Hermite, Catmull-Rom and auto-handle Bezier segments become
/// CUBICSPLINE), baked to LINEAR keys at bake_fps otherwise. Other properties are skipped and
/// listed in the returned warnings.
Result<std::vector<std::string>> write_gltf(const std::string& path, std::span<const RawClip> clips,
                                            const GltfExportOptions& options = {});

/// The glTF file as bytes (what write_gltf writes), for the studio's download.
Result<std::string> gltf_bytes(std::span<const RawClip> clips, const GltfExportOptions& options,
                               std::vector<std::string>* warnings = nullptr);

/// Writes a file read_gltf read back as glTF (atomically; .glb by the path's extension): its nodes
/// (hierarchy and rest transforms), skins (joints, inverse bind matrices, skeleton root), skinned
/// meshes (POSITION, NORMAL, indices, JOINTS_n as unsigned short, WEIGHTS_n as float) and animations
/// (exported as write_gltf's clips are). So skins round-trip: reading the written file gives the same
/// skeleton, skins and poses. What read_gltf does not keep (materials, textures, meshes without a
/// skin, morph targets, cameras) is not written; the warnings say what else was skipped.
Result<std::vector<std::string>> write_gltf(const std::string& path, const GltfAnimations& file, const GltfExportOptions& options = {});

/// The same as bytes.
Result<std::string> gltf_bytes(const GltfAnimations& file, const GltfExportOptions& options, std::vector<std::string>* warnings = nullptr);

}  // namespace kinema::anim
