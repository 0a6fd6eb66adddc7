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

/// What Kinema takes from a glTF file: the nodes and one clip per animation.
struct GltfAnimations {
  std::vector<GltfNode> nodes;
  std::vector<RawClip> clips;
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

}  // namespace kinema::anim
