// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Cleaning captured motion: a clip sampled into evenly spaced poses, filtered without lag, its feet's
// contacts with the ground found and the feet held still while they last.
#include <span>
#include <vector>

#include "kinema/anim/clip.h"
#include "kinema/core/result.h"
#include "kinema/mocap/bone_map.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::mocap {

/// Poses every frame_time seconds: what the clean-up steps work on.
struct PoseSequence {
  double frame_time = 0.0;
  std::vector<skeleton::Pose> frames;
};

/// The clip sampled every `frame_time` seconds over its duration (rotations slerped between keys:
/// resampling to another frame rate).
Result<PoseSequence> sample_poses(const skeleton::Skeleton& skeleton, const anim::Clip& clip, double frame_time);

/// A sequence as an editable clip: a key per frame for every joint's rotation, and the translation
/// of the joints whose translation moves (targets by joint name and node index).
anim::RawClip to_raw_clip(const skeleton::Skeleton& skeleton, const PoseSequence& poses);

/// The gain of filter_poses' zero-phase low-pass (a second-order Butterworth run forwards and
/// backwards) at `frequency` Hz: 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^4), 1/2 at the cutoff.
double low_pass_gain(double frequency, double cutoff, double sample_rate) noexcept;

/// Zero-phase low-pass filtering of every joint's translation and rotation: the translations
/// component by component, the rotations on the logarithm of each frame's rotation relative to the
/// rest (each frame's rotation first turned to the previous one's hemisphere, and rotation vectors
/// unwrapped past half a turn). The ends are padded by reflection so they do not droop. `cutoff` in
/// Hz must be below half the frame rate.
Status filter_poses(const skeleton::Skeleton& skeleton, PoseSequence& poses, double cutoff);

/// When each foot is on the ground.
struct FootContacts {
  std::vector<std::vector<char>> on;  ///< [foot][frame]: 1 in contact (feet: left, right).
  float ground = 0.0F;                ///< The ground height used (the lowest ankle height of the sequence).
};

struct ContactOptions {
  /// A foot is planted when its ankle is below ground + height and moves slower than speed, and
  /// lifts when it is above ground + 1.5 height or faster than 2 speed (hysteresis). Negative: from
  /// the hip height at rest (height 8% of it, speed 40% of it a second).
  float height = -1.0F;
  float speed = -1.0F;
};

/// Finds each foot's contacts (the map's leftFoot and rightFoot, their ankles) frame by frame.
Result<FootContacts> find_foot_contacts(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses,
                                        const ContactOptions& options = {});

/// The most a planted foot's ankle travels over the ground during any one contact (metres or the
/// skeleton's units): what foot-skate removal brings down.
float foot_skate(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses, const FootContacts& contacts);

/// Holds each planted foot where it was when its contact began, by two-bone IK on the leg (upper
/// leg, lower leg, foot), easing in and out over `blend` frames at each contact's ends.
Status remove_foot_skate(const skeleton::Skeleton& skeleton, const BoneMap& map, PoseSequence& poses, const FootContacts& contacts,
                         int blend = 4);

/// The hips' travel over the ground, frame by frame (what extract_root_motion takes out).
struct RootMotion {
  std::vector<glm::vec3> offset;  ///< Per frame: the hips' horizontal (x, z) move from frame 0, in model space (y is 0).
  std::vector<float> yaw;         ///< Per frame: the hips' turn about +y from frame 0 (radians; all 0 unless asked for).
};

/// A walk played in place: each frame's hips moved back over their frame-0 spot (their height kept)
/// and, with `turn`, turned back by their heading's change about +y. Returns what was taken out.
Result<RootMotion> extract_root_motion(const skeleton::Skeleton& skeleton, const BoneMap& map, PoseSequence& poses, bool turn = false);

/// And back: the travel (and turn) put on again.
Status apply_root_motion(const skeleton::Skeleton& skeleton, const BoneMap& map, PoseSequence& poses, const RootMotion& motion);

/// A loop in a sequence: frames first .. last - 1 repeat, frame `last` being the one most like `first`.
struct Loop {
  std::size_t first = 0, last = 0;
  float distance = 0.0F;  ///< Of the two frames' poses (see find_loop), in the skeleton's units.
};

struct LoopOptions {
  double min_seconds = 0.5;  ///< The shortest loop looked for.
  double max_seconds = 0.0;  ///< The longest (0: any), to ask for one step cycle, say.
  int window = 3;            ///< Frames compared from each end (so that poses alike but moving apart do not match).
};

/// The frame pair whose poses are nearest, at least min_seconds apart: the mean distance of every
/// joint from where it is in the other frame, both taken relative to the hips' spot on the ground and
/// heading, over `window` frames from each (Kovar, Gleicher and Pighin's point-cloud distance, 2002,
/// without their fitted transform).
Result<Loop> find_loop(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses, const LoopOptions& options = {});

/// The loop as a sequence played in place, the seam blended over `blend` frames (each of the last
/// frames eased towards the frame as far before `first`), with what one cycle travels and turns for a
/// game to move the character by.
struct LoopedSequence {
  PoseSequence poses;
  glm::vec3 travel{0.0F};  ///< Per cycle, model space, horizontal.
  float turn = 0.0F;       ///< Per cycle, radians about +y.
};
Result<LoopedSequence> make_loop(const skeleton::Skeleton& skeleton, const BoneMap& map, const PoseSequence& poses, const Loop& loop, int blend = 6);

}  // namespace kinema::mocap
