// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "ik_jacobian.h"

#include <algorithm>
#include <cmath>

#include "kinema/core/portable_math.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton::detail {
namespace {

struct Mover {
  int joint;
  const JointLimit* limit;
  int first_col;
  int dofs;  // 1 (hinge) or 3
};

}  // namespace

void gram(const JacobianSystem& s, std::vector<double>& out) {
  const auto m = static_cast<std::size_t>(s.rows), n = static_cast<std::size_t>(s.cols);
  out.assign(m * m, 0.0);
  for (std::size_t a = 0; a < m; ++a) {
    for (std::size_t b = a; b < m; ++b) {
      double sum = 0.0;
      for (std::size_t c = 0; c < n; ++c) sum += s.j[a * n + c] * s.j[b * n + c];
      out[a * m + b] = out[b * m + a] = sum;
    }
  }
}

void transpose_times(const JacobianSystem& s, std::span<const double> y, std::vector<double>& out) {
  const auto m = static_cast<std::size_t>(s.rows), n = static_cast<std::size_t>(s.cols);
  out.assign(n, 0.0);
  for (std::size_t a = 0; a < m; ++a) {
    for (std::size_t c = 0; c < n; ++c) out[c] += s.j[a * n + c] * y[a];
  }
}

void clamp_blocks(std::vector<double>& v, double length) {
  for (std::size_t b = 0; b + 2 < v.size(); b += 3) {
    const double l = std::sqrt(v[b] * v[b] + v[b + 1] * v[b + 1] + v[b + 2] * v[b + 2]);
    if (l > length) {
      for (std::size_t k = 0; k < 3; ++k) v[b + k] *= length / l;
    }
  }
}

void clamp_max_abs(std::span<double> v, double limit) {
  double most = 0.0;
  for (const double x : v) most = std::max(most, std::abs(x));
  if (most > limit) {
    for (double& x : v) x *= limit / most;
  }
}

IkResult solve_jacobian(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings, JacobianStep step,
                        Pose& pose, std::span<glm::mat4> model) {
  IkResult r;
  // The joints that turn: every chain joint but the effectors (whose rotation does not move them),
  // and an effector too when its goal has an orientation. Each once, in skeleton order.
  std::vector<std::pair<int, const JointLimit*>> turning;
  double reach = 0.0;
  for (const IkEffector& f : effectors) {
    const std::size_t n = f.chain.joints.size();
    double length = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (k + 1 < n || f.goal.orientation) turning.emplace_back(f.chain.joints[k], f.chain.limit(k));
      if (k + 1 < n) {
        length += glm::length(glm::vec3(model[static_cast<std::size_t>(f.chain.joints[k + 1])][3] -
                                        model[static_cast<std::size_t>(f.chain.joints[k])][3]));
      }
    }
    reach = std::max(reach, length);
  }
  std::sort(turning.begin(), turning.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  turning.erase(std::unique(turning.begin(), turning.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), turning.end());
  std::vector<Mover> movers;
  int cols = 0;
  for (const auto& [joint, limit] : turning) {
    const int dofs = limit != nullptr && limit->kind == JointLimit::Kind::Hinge ? 1 : 3;
    movers.push_back({joint, limit, cols, dofs});
    cols += dofs;
  }
  int rows = 0;
  for (const IkEffector& f : effectors) rows += f.goal.orientation ? 6 : 3;

  JacobianSystem sys;
  sys.rows = rows;
  sys.cols = cols;
  sys.reach = std::max(reach, 1e-6);
  sys.j.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0.0);
  sys.e.assign(static_cast<std::size_t>(rows), 0.0);
  std::vector<double> dtheta;
  std::vector<glm::vec3> axes(static_cast<std::size_t>(cols));
  std::vector<glm::vec3> origins(movers.size());

  std::vector<int> turning_joints;
  for (const Mover& mv : movers) turning_joints.push_back(mv.joint);
  // The best pose seen is kept (by its largest errors, a radian weighed as the reach): clamping to
  // limits can make steps worse.
  const auto score = [&] { return r.error + r.angular_error * static_cast<float>(sys.reach); };
  measure(effectors, model, settings, r);
  BestPose best(turning_joints, pose, score());
  while (!r.reached && r.iterations < settings.max_iterations) {
    ++r.iterations;
    // The axes of every angle, in model space, at the current pose.
    for (std::size_t m = 0; m < movers.size(); ++m) {
      const Mover& mv = movers[m];
      origins[m] = glm::vec3(model[static_cast<std::size_t>(mv.joint)][3]);
      if (mv.dofs == 1) {
        axes[static_cast<std::size_t>(mv.first_col)] = glm::normalize(model_rotation(model, mv.joint) * glm::normalize(mv.limit->axis));
      } else {
        for (int a = 0; a < 3; ++a) {
          glm::vec3 axis(0.0F);
          axis[a] = 1.0F;
          axes[static_cast<std::size_t>(mv.first_col + a)] = axis;
        }
      }
    }
    std::fill(sys.j.begin(), sys.j.end(), 0.0);
    std::size_t row = 0;
    const auto n = static_cast<std::size_t>(cols);
    for (const IkEffector& f : effectors) {
      const int e = f.chain.joints.back();
      const glm::vec3 s(model[static_cast<std::size_t>(e)][3]);
      const double w = f.weight;
      const glm::vec3 de = f.goal.position - s;
      for (std::size_t k = 0; k < 3; ++k) sys.e[row + k] = w * de[static_cast<glm::length_t>(k)];
      for (std::size_t m = 0; m < movers.size(); ++m) {
        const Mover& mv = movers[m];
        // Only the effector's ancestors (and itself) move it.
        if (!(mv.joint <= e && e < skeleton.subtree_end(static_cast<std::size_t>(mv.joint)))) continue;
        for (int a = 0; a < mv.dofs; ++a) {
          const auto c = static_cast<std::size_t>(mv.first_col + a);
          const glm::vec3 ds = glm::cross(axes[c], s - origins[m]);
          for (std::size_t k = 0; k < 3; ++k) sys.j[(row + k) * n + c] = w * ds[static_cast<glm::length_t>(k)];
          if (f.goal.orientation) {
            for (std::size_t k = 0; k < 3; ++k) sys.j[(row + 3 + k) * n + c] = w * sys.reach * axes[c][static_cast<glm::length_t>(k)];
          }
        }
      }
      if (f.goal.orientation) {
        // The rotation vector from the effector's orientation to the goal's.
        glm::quat d = *f.goal.orientation * glm::inverse(model_rotation(model, e));
        if (d.w < 0.0F) d = -d;
        const glm::vec3 v(d.x, d.y, d.z);
        const float sl = glm::length(v);
        const glm::vec3 rv = sl > 0.0F ? v * (2.0F * portable::atan2(sl, d.w) / sl) : glm::vec3(0.0F);
        for (std::size_t k = 0; k < 3; ++k) sys.e[row + 3 + k] = w * sys.reach * rv[static_cast<glm::length_t>(k)];
      }
      row += f.goal.orientation ? 6 : 3;
    }
    step(sys, settings, dtheta);
    // Every joint's turn from its angle changes, seen from its parent's frame before any turn moved it.
    for (const Mover& mv : movers) {
      glm::vec3 omega(0.0F);
      for (int a = 0; a < mv.dofs; ++a) {
        const auto c = static_cast<std::size_t>(mv.first_col + a);
        omega += axes[c] * static_cast<float>(dtheta[c]);
      }
      const float angle = glm::length(omega);
      if (!(angle > 0.0F)) continue;
      const auto j = static_cast<std::size_t>(mv.joint);
      const int p = skeleton.parents()[j];
      const glm::quat parent = p < 0 ? glm::quat(1.0F, 0.0F, 0.0F, 0.0F) : model_rotation(model, p);
      pose.rotation[j] = turned_local(skeleton, mv.joint, parent, pose.rotation[j], portable::angle_axis(angle, omega / angle), mv.limit);
    }
    // Forward kinematics from each topmost turning joint.
    local_to_model(skeleton, pose, std::span<const int>(turning_joints), model);
    measure(effectors, model, settings, r);
    best.offer(pose, score());
  }
  if (!r.reached) {
    best.restore_if_better(score(), skeleton, pose, model);
    measure(effectors, model, settings, r);
  }
  return r;
}

}  // namespace kinema::skeleton::detail
