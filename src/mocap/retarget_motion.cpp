// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/mocap/retarget_motion.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinema/skeleton/clip_binding.h"

namespace kinema::mocap {

Result<RetargetedMotion> retarget_motion(const Retargeter& retargeter, const anim::Clip& capture, const BoneMap& target_map, double frame_time, const MotionCleanup& cleanup) {
  if (!(frame_time > 0.0) || !std::isfinite(frame_time)) return fail("retarget: the frame time must be above 0 seconds");
  if (!(cleanup.filter >= 0.0) || !std::isfinite(cleanup.filter)) return fail("retarget: the filter's cutoff must be 0 (off) or above");
  const double duration = std::max(0.0, capture.duration());
  const double frames = std::floor(duration / frame_time + 1e-6) + 1.0;
  if (frames > 1e7) return fail("retarget: more than 10 million frames");
  const skeleton::Skeleton& target = retargeter.target();
  RetargetedMotion out;
  out.poses.frame_time = frame_time;
  out.poses.frames.resize(static_cast<std::size_t>(frames));
  skeleton::ClipSampler sampler(retargeter.source(), capture);
  skeleton::Pose source_pose;
  for (std::size_t f = 0; f < out.poses.frames.size(); ++f) {
    sampler.sample(std::min(static_cast<double>(f) * frame_time, duration), source_pose);
    retargeter.retarget(source_pose, out.poses.frames[f]);
  }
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
