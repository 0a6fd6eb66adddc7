// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_two_bone.h"

#include <algorithm>
#include <cmath>

#include "ik_chain_state.h"
#include "kinema/core/portable_math.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {
namespace {

// The rotation by the angle between u and v about `axis` (both perpendicular to it), the short way;
// half a turn about the axis when they are opposite (rotation_between would pick any axis).
glm::quat turn_about(const glm::vec3& u, const glm::vec3& v, const glm::vec3& axis) noexcept {
  const float uv = std::sqrt(glm::dot(u, u) * glm::dot(v, v));
  if (glm::dot(u, v) < -0.999999F * uv) return glm::quat(0.0F, axis.x, axis.y, axis.z);
  return rotation_between(u, v);
}

}  // namespace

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
  detail::ChainState c(skeleton, chain, pose, model);
  const glm::vec3 target = goal.position;
  const glm::vec3 ps = c.position(0);
  const float a = glm::length(c.position(1) - ps), b = glm::length(c.position(2) - c.position(1));
  const glm::vec3 to_target = target - ps;
  const float distance = glm::length(to_target);
  // The distance aimed for: within [|a - b|, a + b], softened near full reach.
  const float want = std::clamp(soft_reach(distance, a + b, settings.soften), std::abs(a - b), a + b);
  // 1. The middle joint's bend, by the law of cosines: turn it by (wanted - current) angle between
  //    its two bones, from their cosines and sines alone (no inverse trigonometry).
  const glm::vec3 u = ps - c.position(1), v = c.position(2) - c.position(1);
  // In double: near full extension the sines are small differences of nearly equal numbers. The
  // current angle's sine from the cross product (accurate for small angles), the wanted one's from
  // its cosine.
  const double ad = a, bd = b, wd = want;
  const double cos_now = std::clamp(static_cast<double>(glm::dot(u, v)) / (ad * bd), -1.0, 1.0);
  const double sin_now = std::min(1.0, static_cast<double>(glm::length(glm::cross(u, v))) / (ad * bd));
  const double cos_want = std::clamp((ad * ad + bd * bd - wd * wd) / (2.0 * ad * bd), -1.0, 1.0);
  const double sin_want = std::sqrt((1.0 - cos_want) * (1.0 + cos_want));
  const double cos_d = std::clamp(cos_want * cos_now + sin_want * sin_now, -1.0, 1.0);
  const double sin_d = sin_want * cos_now - cos_want * sin_now;
  glm::vec3 axis = glm::cross(u, v);
  if (glm::dot(axis, axis) < 1e-12F * a * a * b * b) axis = glm::cross(u, settings.pole);  // straight: bend towards the pole
  if (glm::dot(axis, axis) < 1e-12F) axis = glm::cross(u, glm::vec3(0, 0, 1)) + glm::cross(u, glm::vec3(0, 1, 0)) * 0.5F;
  axis = glm::normalize(axis);
  // Turning the middle joint about axis by d opens (or closes) the angle from u to v; its half angle.
  // For small turns the half angle's sine from sin d (1 - cos d would lose it to rounding).
  const double hc = std::sqrt(0.5 * (1.0 + cos_d));
  const double hs = cos_d > 0.0 ? sin_d / (2.0 * hc) : std::sqrt(0.5 * (1.0 - cos_d)) * (sin_d < 0.0 ? -1.0 : 1.0);
  const auto half_cos = static_cast<float>(hc), half_sin = static_cast<float>(hs);
  c.turn_free_once(1, glm::quat(half_cos, axis.x * half_sin, axis.y * half_sin, axis.z * half_sin));
  if (distance > 0.0F) {
    // 2. The start joint points the end at the target, and 3. turns about the start-target axis so
    //    that the middle joint goes into the pole's half plane, then by the twist: one turn, the
    //    middle joint's place after the first found by turning it alone.
    const glm::quat aim = rotation_between(c.position(2) - ps, to_target);
    const glm::vec3 n = to_target / distance;
    const glm::vec3 pm = aim * (c.position(1) - ps);
    const glm::vec3 mid_off = pm - glm::dot(pm, n) * n;
    const glm::vec3 pole_off = settings.pole - glm::dot(settings.pole, n) * n;
    glm::quat spin(1.0F, 0.0F, 0.0F, 0.0F);
    if (glm::dot(mid_off, mid_off) > 1e-12F && glm::dot(pole_off, pole_off) > 1e-12F) spin = turn_about(mid_off, pole_off, n);
    if (settings.twist != 0.0F) spin = portable::angle_axis(settings.twist, n) * spin;
    c.turn_free_once(0, spin * aim);
    // The turn about the axis moves the end by float rounding only: aim once more (a correction of
    // about 1e-7 rad) where that leaves it off the line to the target by more than a quarter of the
    // tolerance, so that reachable targets are met to it.
    const glm::vec3 end = c.position(2) - ps;
    if (glm::dot(glm::cross(end, n), glm::cross(end, n)) > 0.0625F * settings.tolerance * settings.tolerance) {
      c.turn_free_once(0, rotation_between(end, to_target));
    }
  }
  // Stiffness keeps part of each joint's old rotation; limits clamp what is left.
  if (!chain.limits.empty()) {
    for (std::size_t k = 0; k < 2; ++k) {
      const JointLimit& limit = chain.limits[k];
      const auto j = static_cast<std::size_t>(chain.joints[k]);
      glm::quat q = c.local(k);
      if (limit.stiffness > 0.0F) q = glm::normalize(portable::slerp(pose.rotation[j], q, 1.0F - limit.stiffness));
      c.set_local(k, clamp_to_limit(limit, skeleton.rest_pose().rotation[j], q));
      c.follow(k);
    }
  }
  // The end joint's orientation from the chain's rotations (orient_effector would decompose the
  // matrices the store makes, and make its subtree's again).
  if (goal.orientation) c.orient_end(*goal.orientation);
  c.store(pose, model);
  IkSettings measured;
  measured.tolerance = settings.tolerance;
  measured.angular_tolerance = settings.angular_tolerance;
  measure(chain, goal, model, c.rotation(2), measured, r);
  return r;
}

}  // namespace kinema::skeleton
