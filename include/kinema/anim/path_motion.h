// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Motion along a path: an object travels a 3D curve of the curve module at constant speed (by arc
// length), with an easing curve over its progress, and turns to face along the tangent.
#include <cstdint>
#include <utility>
#include <vector>

#include "kinema/anim/easing.h"
#include "kinema/core/math.h"
#include "kinema/curve/arc_length.h"
#include "kinema/curve/frames.h"

namespace kinema::anim {

/// How a path follower turns.
enum class PathOrientation : std::uint8_t {
  Fixed,               ///< Keeps the identity rotation.
  Tangent,             ///< +Z along the tangent, +Y as close to the up vector as it can be (three.js's
                       ///< Object3D.lookAt convention for objects); undefined where the tangent is up.
  RotationMinimizing,  ///< +Z along the tangent, the normal carried by rotation-minimising frames
                       ///< (Wang et al. 2008, double reflection): no twist, no flip at vertical tangents.
};

/// A follower's pose: where it is and how it is turned.
struct PathPose {
  Vec3 position{0.0};                 ///< On the curve, in the curve's space.
  Quat rotation{1.0, 0.0, 0.0, 0.0};  ///< Object to curve space.
  double parameter = 0.0;             ///< The curve parameter reached.
};

/// The rotation whose +Z is `forward` and whose +Y is `up` projected to be perpendicular to it.
Quat look_rotation(const Vec3& forward, const Vec3& up) noexcept;

/// Follows any 3D curve of the curve module (BezierSpline<3>, CatmullRomSpline<3>, BSpline<3>, ...).
template <curve::DifferentiableCurve C>
class PathMotion {
 public:
  /// A follower over `curve`; `frames` rotation-minimising frames are precomputed along the length.
  explicit PathMotion(C curve, Ease easing = Ease::Linear, PathOrientation orientation = PathOrientation::Tangent,
                      Vec3 up = kUp, int frames = 256)
      : table_(std::move(curve), 64), easing_(easing), orientation_(orientation), up_(up) {
    const int n = std::max(2, frames);
    std::vector<double> u(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) u[static_cast<std::size_t>(i)] = table_.parameter_at_fraction(static_cast<double>(i) / (n - 1));
    frames_ = curve::rotation_minimizing_frames(table_.curve(), u, up_);
  }

  /// The pose at progress p in [0, 1] of the journey (clamped): the eased progress is the fraction of
  /// the curve's length travelled, so equal steps of p (with Ease::Linear) cover equal lengths.
  [[nodiscard]] PathPose at(double p) const {
    PathPose pose;
    const double f = ease(easing_, std::clamp(p, 0.0, 1.0));
    pose.parameter = table_.parameter_at_fraction(f);
    pose.position = table_.curve().evaluate(pose.parameter);
    if (orientation_ == PathOrientation::Fixed) return pose;
    const Vec3 d = table_.curve().derivative(pose.parameter);
    const double speed = glm::length(d);
    if (!(speed > 0.0)) return pose;
    const Vec3 tangent = d / speed;
    if (orientation_ == PathOrientation::Tangent) {
      pose.rotation = look_rotation(tangent, up_);
      return pose;
    }
    // The nearest precomputed frame before the point, carried the rest of the way by one more
    // double reflection.
    const std::size_t n = frames_.size();
    const double x = f * static_cast<double>(n - 1);
    const std::size_t i = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, std::floor(x))));
    const curve::Frame& a = frames_[i];
    const Vec3 v1 = pose.position - a.position;
    const double c1 = glm::dot(v1, v1);
    Vec3 rl = a.normal;
    Vec3 tl = a.tangent;
    if (c1 > 0.0) {
      rl = a.normal - (2.0 / c1) * glm::dot(v1, a.normal) * v1;
      tl = a.tangent - (2.0 / c1) * glm::dot(v1, a.tangent) * v1;
    }
    const Vec3 v2 = tangent - tl;
    const double c2 = glm::dot(v2, v2);
    Vec3 normal = c2 > 0.0 ? rl - (2.0 / c2) * glm::dot(v2, rl) * v2 : rl;
    pose.rotation = look_rotation(tangent, normal);
    return pose;
  }

  /// The pose after `time` seconds of a journey lasting `duration` seconds.
  [[nodiscard]] PathPose at_time(double time, double duration) const {
    return at(duration > 0.0 ? time / duration : 1.0);
  }

  [[nodiscard]] double length() const noexcept { return table_.length(); }
  [[nodiscard]] const C& curve() const noexcept { return table_.curve(); }

 private:
  curve::ArcLengthTable<C> table_;
  Ease easing_;
  PathOrientation orientation_;
  Vec3 up_;
  std::vector<curve::Frame> frames_;
};

}  // namespace kinema::anim
