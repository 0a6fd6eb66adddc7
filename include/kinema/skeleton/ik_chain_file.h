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
// relative to the joint before. Angles are radians (as glTF's), rotations [x, y, z, w] quaternions.
// Errors name the file and the JSON path ("arm.json: joints[1].limit.hinge.min: 0.5 is above max 0.2").
#include <string>
#include <string_view>
#include <vector>

#include "kinema/core/result.h"
#include "kinema/skeleton/ik.h"

namespace kinema::skeleton {

struct IkChainFile {
  std::string name;
  Skeleton skeleton;              ///< The chain's joints, root first.
  std::vector<int> joints;        ///< 0, 1, ..., n - 1.
  std::vector<JointLimit> limits;  ///< One per joint (Free where the file gives none).
  [[nodiscard]] IkChain chain() const noexcept { return IkChain(joints, limits); }
};

/// Parses the text of a chain file.
Result<IkChainFile> ik_chain_from_json_text(std::string_view text);

/// Reads a chain file; errors start with the path.
Result<IkChainFile> read_ik_chain_file(const std::string& path);

}  // namespace kinema::skeleton
