// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_aim.h"

#include <cmath>

#include "kinema/core/portable_math.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {
namespace {

struct Aim {
  glm::vec3 origin;
  glm::vec3 forward;  // unit
};

Aim aim_of(std::span<const glm::mat4> model, int joint, const AimSettings& settings) noexcept {
  const glm::mat4& m = model[static_cast<std::size_t>(joint)];
  return {glm::vec3(m * glm::vec4(settings.offset, 1.0F)), glm::normalize(model_rotation(model, joint) * glm::normalize(settings.forward))};
}

}  // namespace

IkResult solve_aim(const Skeleton& skeleton, const IkChain& chain, const glm::vec3& target, const AimSettings& settings, Pose& pose,
                   std::span<glm::mat4> model) noexcept {
  IkResult r;
  const std::size_t n = chain.joints.size();
  const int last = chain.joints.back();
  // Up towards the pole: a turn of the last joint about its forward axis, plus the twist.
  const auto lean = [&] {
    const Aim aim = aim_of(model, last, settings);
    const glm::vec3 up = model_rotation(model, last) * settings.up;
    const glm::vec3 u = up - glm::dot(up, aim.forward) * aim.forward;
    const glm::vec3 p = settings.pole - glm::dot(settings.pole, aim.forward) * aim.forward;
    float angle = settings.twist;
    if (glm::dot(u, u) > 1e-12F && glm::dot(p, p) > 1e-12F) angle += portable::atan2(glm::dot(glm::cross(u, p), aim.forward), glm::dot(u, p));
    if (angle != 0.0F) rotate_in_model_space(skeleton, last, portable::angle_axis(angle, aim.forward), pose, model, chain.limit(n - 1));
  };
  for (std::size_t k = 0; k < n; ++k) {
    const float w = settings.weights.empty() ? (k + 1 == n ? 1.0F : 0.0F) : settings.weights[k];
    if (!(w > 0.0F) && k + 1 < n) continue;
    // The last joint aims and leans in turn a few times: with an offset off the forward axis, leaning
    // about the joint's origin moves the aim's line, and aiming moves the up axis.
    const int repeats = k + 1 == n ? 4 : 1;
    for (int i = 0; i < repeats; ++i) {
      const Aim aim = aim_of(model, last, settings);
      const glm::quat turn = rotation_between(aim.forward, target - aim.origin);
      const glm::quat part = w >= 1.0F ? turn : portable::slerp(glm::quat(1.0F, 0.0F, 0.0F, 0.0F), turn, w);
      rotate_in_model_space(skeleton, chain.joints[k], part, pose, model, chain.limit(k));
      if (k + 1 == n) {
        lean();
        if (w >= 1.0F) {  // and aim once more, so that the aim is what is exact
          const Aim again = aim_of(model, last, settings);
          rotate_in_model_space(skeleton, last, rotation_between(again.forward, target - again.origin), pose, model, chain.limit(k));
        }
      }
    }
    ++r.iterations;
  }
  const Aim now = aim_of(model, last, settings);
  const glm::vec3 to = target - now.origin;
  const float distance = glm::length(to);
  r.angular_error = distance > 0.0F ? angle_between(glm::quat(1.0F, 0.0F, 0.0F, 0.0F), rotation_between(now.forward, to)) : 0.0F;
  r.error = glm::length(to - glm::dot(to, now.forward) * now.forward);
  r.reached = r.angular_error <= settings.angular_tolerance;
  return r;
}

}  // namespace kinema::skeleton
