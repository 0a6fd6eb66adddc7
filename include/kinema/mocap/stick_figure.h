// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A skeleton and its clip as a glTF file that any viewer plays: what `kinema convert walk.bvh
// walk.glb` writes, since a capture has joints but nothing to see.
#include "kinema/anim/gltf.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::mocap {

/// A node per joint (its rest transform; node i is joint i), one skin over all of them (inverse
/// bind matrices from the rest pose), a skinned mesh with a tapered bone (an octahedron, flat
/// shaded) from each joint to each of its children bound rigidly to the joint, and the clip, whose
/// targets must carry the joints' indices as node indices (bvh_raw_clip's do).
anim::GltfAnimations stick_figure_gltf(const skeleton::Skeleton& skeleton, const anim::RawClip& clip);

}  // namespace kinema::mocap
