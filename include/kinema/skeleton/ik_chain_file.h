// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// IK chain files (docs/schema/ik-chain.schema.json), what `kinema ik` reads: a chain of joints, each
// the child of the one before, with rest transforms and optional joint limits:
//   {"format": "kinema-ik-chain", "version": 1, "name": "arm",
//    "joints": [{"name": "shoulder", "translation": [0, 1.4, 0], "rotation": [0, 0, 0, 1],
//                "limit": {"ball": {"axis": [0, 1, 0], "up": [1, 0, 0], "swing": [1.2, 0.8], "twist": [-0.5, 0.5]}},
//                "stiffness": 0.1},
//               {"name": "elbow", "translation": [0, 0.3, 0], "limit": {"hinge": {"axis": [1, 0, 0], "min": 0, "max": 2.6}}},
//               {"name": "wrist", "translation": [0, 0.25, 0]}]}
// The first joint's translation and rotation place the chain in model space; each later joint's are
// relative to its parent: the joint before, or the earlier joint its "parent" names, which makes a
// tree (a Y with two branches has two end effectors, solved together by the Jacobian solvers). Angles are radians (as glTF's), rotations [x, y, z, w] quaternions.
// Errors name the file and the JSON path ("arm.json: joints[1].limit.hinge.min: 0.5 is above max 0.2").
#include <string>
#include <string_view>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

struct IkChainFile {
  std::string name;
  Skeleton skeleton;               ///< The file's joints, depth first (the file's own order when it already is).
  std::vector<JointLimit> limits;  ///< One per joint (Free where the file gives none).
  /// Per end effector (a joint without children, in the skeleton's order): the joints from the root to it, and
  /// their limits.
  std::vector<std::vector<int>> paths;
  std::vector<std::vector<JointLimit>> path_limits;
  /// The chain to end effector k.
  [[nodiscard]] IkChain chain(std::size_t k = 0) const noexcept { return IkChain(paths[k], path_limits[k]); }
};

/// Parses the text of a chain file.
Result<IkChainFile> ik_chain_from_json_text(std::string_view text);

/// Reads a chain file; errors start with the path.
Result<IkChainFile> read_ik_chain_file(const std::string& path);

}  // namespace kinema::skeleton
