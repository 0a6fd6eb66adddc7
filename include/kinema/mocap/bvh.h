// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Biovision Hierarchy (BVH) motion capture files: read strictly (every count checked, every error
// naming the file, line and column), turned into a skeleton and a clip of the anim module, and
// written back from any skeleton and clip.
//
// A BVH joint's local transform is T(OFFSET + position channels) * R(first rotation channel) *
// R(second) * R(third), the rotations in the order its CHANNELS line lists them, each about the
// parent's axes as turned by the ones before it (intrinsic), in degrees. Readers differ on the root:
// three.js's BVHLoader adds the ROOT OFFSET to the root's position channels, others (PyMO, and the
// convention that root positions are absolute) do not; RootOffset chooses, with three.js's as the
// default. Units are the file's (CMU's are inches divided by about 2.3; nothing is rescaled).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "kinema/anim/clip.h"
#include "kinema/anim/rotation.h"
#include "kinema/core/result.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::mocap {

enum class BvhChannel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

/// "Xposition", ..., "Zrotation".
const char* to_string(BvhChannel c) noexcept;

/// A joint of the hierarchy, in file order (parents before children). An End Site is a joint with
/// no channels and no name in the file.
struct BvhJoint {
  std::string name;  ///< As in the file; End Sites get "<parent>_End" (made unique), see end_site.
  int parent = -1;
  glm::dvec3 offset{0.0};
  std::vector<BvhChannel> channels;
  bool end_site = false;
  int line = 0;  ///< Where the joint starts in the file (for later errors).
};

/// A file as read: the hierarchy and the motion, frame by frame, in the channels' file order.
struct Bvh {
  std::vector<BvhJoint> joints;
  std::size_t frame_count = 0;
  double frame_time = 0.0;      ///< Seconds, > 0.
  std::vector<double> motion;   ///< frame_count x channel_count() numbers, as in the file.
  std::vector<std::size_t> first_channel;  ///< Per joint: its first channel's column in a frame.
  std::size_t channel_count = 0;           ///< Numbers per frame.
};

/// Parses BVH text. Errors read "SOURCE:LINE:COLUMN: what" (a missing brace, an unknown channel or
/// keyword, a non-number, a frame with too few or too many numbers, fewer frames than "Frames:" says,
/// a non-finite number, zero frames, a non-positive frame time). Tabs, CRLF line ends and extra
/// whitespace are fine; ".0083333" without a leading zero is a number.
Result<Bvh> parse_bvh(std::string_view text, const std::string& source);

/// Reads and parses a file (errors name the path).
Result<Bvh> read_bvh(const std::string& path);

/// Whether the ROOT OFFSET is added to the root's position channels (three.js's BVHLoader, the
/// default) or the root's position channels are absolute (PyMO, MotionBuilder's exporter).
enum class RootOffset : std::uint8_t { AddedToChannels, Ignored };

struct BvhImportOptions {
  RootOffset root_offset = RootOffset::AddedToChannels;
  bool end_sites = true;  ///< End Sites as joints (the bones' tips, for drawing).
};

/// A capture as the engine uses it: the skeleton (rest pose = OFFSETs, identity rotations; joints in
/// file order, which is depth first) and one clip whose tracks target its joints by name
/// (translation for joints with position channels, rotation for joints with rotation channels; a key
/// per frame, linear, so rotations slerp between frames).
struct MotionCapture {
  skeleton::Skeleton skeleton;
  anim::Clip clip;
  double frame_time = 0.0;
  std::size_t frame_count = 0;
};

Result<MotionCapture> to_motion_capture(const Bvh& bvh, const BvhImportOptions& options = {});

/// The two halves of to_motion_capture: the skeleton (each joint's node_index is its own index, so
/// that a glTF export of it keeps the clip's targets), and the editable clip (targets by name and by
/// that index).
Result<skeleton::Skeleton> bvh_skeleton(const Bvh& bvh, const BvhImportOptions& options = {});
Result<anim::RawClip> bvh_raw_clip(const Bvh& bvh, const BvhImportOptions& options = {});

/// Multiplies every length (OFFSETs and position channels) by `factor`: CMU's files, for one, are
/// in units of about 5.6 cm (factor 0.056444 gives metres).
void scale_lengths(Bvh& bvh, double factor) noexcept;

/// Frame f's local transforms (the clip's keys are exactly these).
void frame_pose(const Bvh& bvh, std::size_t frame, const BvhImportOptions& options, const skeleton::Skeleton& skeleton,
                skeleton::Pose& pose);

/// How write_bvh lays the motion out.
struct BvhWriteOptions {
  anim::EulerOrder order = anim::EulerOrder::ZYX;  ///< Rotation channels, as three.js names orders: ZYX is "Zrotation Yrotation Xrotation".
  double frame_time = 0.0;  ///< Seconds between frames; 0: 1/30 s.
  int precision = 6;     ///< Digits after the point.
};

/// What write_bvh made: the text, and what BVH could not hold (scale, renamed joints).
struct BvhText {
  std::string text;
  std::vector<std::string> warnings;
};

/// Writes a skeleton and a clip bound to it (by name or node index, as skeleton::ClipBinding binds)
/// as BVH text: each root a ROOT with three position channels, every other joint a JOINT with three
/// rotation channels in `order` (and three position channels first where its translation moves),
/// childless joints that keep their rest transform as End Sites. A joint's rest rotation is part of
/// each frame's rotation (BVH has no rest rotations); scale is dropped with a warning. Names get
/// their spaces replaced (BVH names are one word). Euler angles are kept continuous from frame to
/// frame (of the equivalent angle triples, the one nearest the previous frame's). Frames are
/// sampled every frame time over the clip's duration.
Result<BvhText> write_bvh(const skeleton::Skeleton& skeleton, const anim::Clip& clip, const BvhWriteOptions& options = {});

}  // namespace kinema::mocap
