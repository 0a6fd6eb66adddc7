// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// A capture retargeted onto a character and cleaned, in one call: what `kinema retarget` writes and
// the studio's mocap page plays. The capture's clip is sampled every frame_time seconds and each
// pose retargeted (Retargeter), then optionally low-passed (filter_poses); the feet's contacts are
// found on the result (find_foot_contacts) and, if asked, the planted feet held still
// (remove_foot_skate), with the skate measured before and after (foot_skate).
#include "kinema/anim/clip.h"
#include "kinema/core/result.h"
#include "kinema/mocap/bone_map.h"
#include "kinema/mocap/cleanup.h"
#include "kinema/mocap/retarget.h"
#include "kinema/skeleton/skeleton.h"

namespace kinema::mocap {

struct MotionCleanup {
  double filter = 0.0;      ///< The low-pass cutoff in Hz; 0: no filtering.
  bool fix_feet = false;    ///< Hold each planted foot where its contact began.
  ContactOptions contacts;  ///< How contacts are found.
  int blend = 4;            ///< Frames over which foot-skate removal eases in and out.
};

struct RetargetedMotion {
  PoseSequence poses;         ///< The character's, every frame_time seconds, cleaned.
  FootContacts contacts;      ///< Found after filtering, before foot-skate removal; empty when the map lacks a foot.
  float skate_before = 0.0F;  ///< foot_skate before foot-skate removal (the character's units).
  float skate_after = 0.0F;   ///< And after it (skate_before without fix_feet).
};

/// Retargets `capture` (a clip on the retargeter's source skeleton) onto the retargeter's target
/// skeleton (mapped by `target_map`) and cleans it. Errors: a frame time not above 0, a cutoff not
/// below half the frame rate, fix_feet with a map that lacks a leg's bones.
Result<RetargetedMotion> retarget_motion(const Retargeter& retargeter, const anim::Clip& capture, const BoneMap& target_map, double frame_time, const MotionCleanup& cleanup = {});

}  // namespace kinema::mocap
