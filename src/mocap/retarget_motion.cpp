// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/retarget_motion.h"

#include <cmath>
#include <string>

namespace kinema::mocap {

Result<RetargetedMotion> retarget_motion(const Retargeter& retargeter, const anim::Clip& capture, const BoneMap& target_map, double frame_time, const MotionCleanup& cleanup) {
  if (!(cleanup.filter >= 0.0) || !std::isfinite(cleanup.filter)) return fail("retarget: the filter's cutoff must be 0 (off) or above");
  // The capture every frame_time seconds (sample_poses checks the frame time and the frame count),
  // each pose retargeted.
  auto source = sample_poses(retargeter.source(), capture, frame_time);
  if (!source) return fail("retarget: " + source.error().message);
  const skeleton::Skeleton& target = retargeter.target();
  RetargetedMotion out;
  out.poses.frame_time = frame_time;
  out.poses.frames.resize(source->frames.size());
  for (std::size_t f = 0; f < source->frames.size(); ++f) retargeter.retarget(source->frames[f], out.poses.frames[f]);
  if (cleanup.filter > 0.0) {
    if (auto ok = filter_poses(target, out.poses, cleanup.filter); !ok) return fail("filter: " + ok.error().message);
  }
  const bool feet = target_map[HumanBone::LeftFoot] >= 0 && target_map[HumanBone::RightFoot] >= 0;
  if (feet || cleanup.fix_feet) {
    auto contacts = find_foot_contacts(target, target_map, out.poses, cleanup.contacts);
    if (!contacts) return fail("foot contacts: " + contacts.error().message);
    out.contacts = std::move(*contacts);
    out.skate_before = foot_skate(target, target_map, out.poses, out.contacts);
    out.skate_after = out.skate_before;
  }
  if (cleanup.fix_feet) {
    if (auto ok = remove_foot_skate(target, target_map, out.poses, out.contacts, cleanup.blend); !ok) return fail("foot-skate removal: " + ok.error().message);
    out.skate_after = foot_skate(target, target_map, out.poses, out.contacts);
  }
  return out;
}

}  // namespace kinema::mocap
