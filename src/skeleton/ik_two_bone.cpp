// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_two_bone.h"

#include <algorithm>
#include <cmath>

#include "kinema/core/portable_math.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {

float soft_reach(float distance, float reach, float soften) noexcept {
  const float start = std::clamp(soften, 0.0F, 1.0F) * reach;
  const float span = reach - start;
  if (distance <= start || !(span > 0.0F)) return std::min(distance, reach);
  // start + span (1 - e^-(x/span)): slope 1 where it begins, approaching the reach from below.
  return start + span * (1.0F - portable::exp(-(distance - start) / span));
}

IkResult solve_two_bone(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const TwoBoneSettings& settings, Pose& pose,
                        std::span<glm::mat4> model) noexcept {
  IkResult r;
  r.iterations = 1;
  const int start = chain.joints[0], mid = chain.joints[1];
  const auto s = static_cast<std::size_t>(start), m = static_cast<std::size_t>(mid), e = static_cast<std::size_t>(chain.joints[2]);
  const glm::vec3 target = goal.position;
  const glm::quat start_before = pose.rotation[s], mid_before = pose.rotation[m];
  const glm::vec3 ps(model[s][3]);
  glm::vec3 pm(model[m][3]), pe(model[e][3]);
  const float a = glm::length(pm - ps), b = glm::length(pe - pm);
  const glm::vec3 to_target = target - ps;
  const float distance = glm::length(to_target);
  // The distance aimed for: within [|a - b|, a + b], softened near full reach.
  const float c = std::clamp(soft_reach(distance, a + b, settings.soften), std::abs(a - b), a + b);
  // 1. The middle joint's bend: the angle at mid between its two bones by the law of cosines.
  const glm::vec3 u = ps - pm, v = pe - pm;
  const float current = portable::acos(std::clamp(glm::dot(u, v) / (a * b), -1.0F, 1.0F));
  const float wanted = portable::acos(std::clamp((a * a + b * b - c * c) / (2.0F * a * b), -1.0F, 1.0F));
  glm::vec3 axis = glm::cross(u, v);
  if (glm::dot(axis, axis) < 1e-12F * a * a * b * b) axis = glm::cross(u, settings.pole);  // straight: bend towards the pole
  if (glm::dot(axis, axis) < 1e-12F) axis = glm::cross(u, glm::vec3(0, 0, 1)) + glm::cross(u, glm::vec3(0, 1, 0)) * 0.5F;
  axis = glm::normalize(axis);
  // Turning mid about axis by (current - wanted) opens (or closes) the angle from u to v.
  rotate_in_model_space(skeleton, mid, portable::angle_axis(wanted - current, axis), pose, model);
  // 2. The start joint points the end at the target.
  pe = glm::vec3(model[e][3]);
  if (distance > 0.0F) rotate_in_model_space(skeleton, start, rotation_between(pe - ps, to_target), pose, model);
  // 3. About the start-target axis: the middle joint into the pole's half plane, then the twist.
  if (distance > 0.0F) {
    const glm::vec3 n = to_target / distance;
    pm = glm::vec3(model[m][3]);
    const glm::vec3 mid_off = (pm - ps) - glm::dot(pm - ps, n) * n;
    const glm::vec3 pole_off = settings.pole - glm::dot(settings.pole, n) * n;
    float angle = settings.twist;
    if (glm::dot(mid_off, mid_off) > 1e-12F && glm::dot(pole_off, pole_off) > 1e-12F) {
      const glm::vec3 x = glm::normalize(mid_off), y = glm::normalize(pole_off);
      angle += portable::atan2(glm::dot(glm::cross(x, y), n), glm::dot(x, y));
    }
    if (angle != 0.0F) rotate_in_model_space(skeleton, start, portable::angle_axis(angle, n), pose, model);
    // The turn about the axis moves the end by float rounding only: aim once more (a correction
    // of about 1e-7 rad) so that reachable targets are met to 1e-6 m.
    pe = glm::vec3(model[e][3]);
    rotate_in_model_space(skeleton, start, rotation_between(pe - ps, to_target), pose, model);
  }
  // Stiffness keeps part of each joint's old rotation; limits clamp what is left.
  if (!chain.limits.empty()) {
    const glm::quat before[2] = {start_before, mid_before};
    for (std::size_t k = 0; k < 2; ++k) {
      const JointLimit& limit = chain.limits[k];
      const auto j = static_cast<std::size_t>(chain.joints[k]);
      if (limit.stiffness > 0.0F) pose.rotation[j] = glm::normalize(portable::slerp(before[k], pose.rotation[j], 1.0F - limit.stiffness));
      pose.rotation[j] = clamp_to_limit(limit, skeleton.rest_pose().rotation[j], pose.rotation[j]);
    }
    local_to_model(skeleton, pose, start, model);
  }
  orient_effector(skeleton, chain, goal, pose, model);
  IkSettings measured;
  measured.tolerance = settings.tolerance;
  measured.angular_tolerance = settings.angular_tolerance;
  measure(chain, goal, model, measured, r);
  return r;
}

}  // namespace kinema::skeleton
