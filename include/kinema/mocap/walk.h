// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A procedural walk: a capture Kinema makes itself (the studio's example, `kinema walk`, and the
// tests' motion whose foot contacts are known exactly). A human skeleton named as the CMU
// database's files are (Hips, LeftUpLeg, LeftLeg, LeftFoot, LeftToeBase, LowerBack, Spine, Spine1,
// Neck, Head, LeftShoulder, LeftArm, LeftForeArm, LeftHand and the right side; metres; y up, facing
// +z, T-pose at rest) walks straight along +z:
//   - each foot is planted for `duty` of the cycle, its ankle still, and swings forward one stride on
//     a cycloid (no speed at lift-off and touch-down) lifted by step_height;
//   - the hips travel at `speed`, lowest in double support and highest at mid-stance (the inverted
//     pendulum of the stance leg), sway over the stance foot and turn with the swinging leg; the
//     chest turns against them;
//   - the legs are placed by two-bone IK (knees forward), the feet level in stance and pitching
//     through the swing; the arms hang and swing against the legs, elbows a little bent.
#include "kinema/core/result.h"
#include "kinema/mocap/bvh.h"

namespace kinema::mocap {

struct WalkSettings {
  double speed = 1.0;         ///< Metres a second along +z.
  double cycle = 1.0;         ///< Seconds per gait cycle (two steps).
  double duty = 0.6;          ///< The share of a cycle a foot is on the ground: above 0.5 (a walk) and below 1.
  double seconds = 4.0;       ///< The clip's length.
  double fps = 60.0;          ///< Frames a second.
  double step_height = 0.08;  ///< The swinging ankle's lift at mid-swing (metres).
};

/// The walk as a capture (a key per frame on every joint). Errors name the setting out of range,
/// including a stride too long for the legs (speed x cycle x duty / 2 ahead of the hips).
Result<MotionCapture> procedural_walk(const WalkSettings& settings = {});

/// Whether foot 0 (left) or 1 (right) is planted at time t: what the walk was built to do.
bool walk_foot_planted(const WalkSettings& settings, int foot, double t) noexcept;

}  // namespace kinema::mocap
