// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik_fabrik_aristidou2011.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "ik_chain_state.h"
#include "kinema/core/portable_math.h"

namespace kinema::skeleton {
namespace {

glm::vec3 toward(const glm::vec3& from, const glm::vec3& to, float length) noexcept {
  const glm::vec3 d = to - from;
  const float l = glm::length(d);
  return l > 0.0F ? from + d * (length / l) : from;
}

void reach_forward(glm::vec3* p, const float* d, std::size_t n, const glm::vec3& root) noexcept {
  p[0] = root;
  for (std::size_t i = 0; i + 1 < n; ++i) p[i + 1] = toward(p[i], p[i + 1], d[i]);
}

// One iteration of Algorithm 1: backward from the target, forward from the root.
void reach_once(glm::vec3* p, const float* d, std::size_t n, const glm::vec3& root, const glm::vec3& target) noexcept {
  p[n - 1] = target;
  for (std::size_t i = n - 1; i-- > 0;) p[i] = toward(p[i + 1], p[i], d[i]);
  reach_forward(p, d, n, root);
}

// The backward pass within limits, as the paper's section 4 has it: each joint placed towards the
// one before it and then moved into the region its child's limit allows, so that the angle at the
// child stays possible. The region is found with the limit itself (clamp_to_limit) rather than the
// paper's ellipse of four quadrants: joint i's frame is the current one turned to the new bone; the
// child's bone direction in that frame, w, is clamped to the limit; and joint i is turned about its
// child until the clamped direction lies along w. (The forward pass within limits is
// to_limited_rotations, exact.)
void reach_back_limited(const Skeleton& skeleton, const IkChain& chain, const Pose& pose, std::span<const glm::mat4> model, glm::vec3* p,
                        const float* d, std::size_t n, const glm::vec3& target) noexcept {
  p[n - 1] = target;
  for (std::size_t i = n - 1; i-- > 0;) {
    p[i] = toward(p[i + 1], p[i], d[i]);
    if (i + 2 >= n) continue;  // the effector's limit turns no bone of the chain
    const JointLimit& limit = chain.limits[i + 1];
    if (limit.kind == JointLimit::Kind::Free) continue;
    const auto child = static_cast<std::size_t>(chain.joints[i + 1]);
    const glm::vec3 bone = pose.translation[child], child_bone = pose.translation[static_cast<std::size_t>(chain.joints[i + 2])];
    const glm::vec3 w = p[i + 2] - p[i + 1];
    if (!(glm::dot(bone, bone) > 0.0F && glm::dot(child_bone, child_bone) > 0.0F && glm::dot(w, w) > 0.0F)) continue;
    const glm::quat now = model_rotation(model, chain.joints[i]);
    const glm::quat frame = glm::normalize(rotation_between(now * bone, p[i + 1] - p[i]) * now);
    const glm::quat& local = pose.rotation[child];
    const glm::quat wanted = glm::normalize(rotation_between(local * child_bone, glm::conjugate(frame) * w) * local);
    const glm::vec3 allowed = frame * (clamp_to_limit(limit, skeleton.rest_pose().rotation[child], wanted) * child_bone);
    const glm::vec3 along_bone = rotation_between(allowed, w) * (frame * bone);
    p[i] = p[i + 1] - glm::normalize(along_bone) * d[i];
  }
}

// Positions to rotations, from the root out: each joint turned so that its bone points at its
// child's new position (on the chain's own rotations), then the pose and its model matrices.
void to_rotations(const Skeleton& skeleton, const IkChain& chain, const glm::vec3* p, Pose& pose, std::span<glm::mat4> model) noexcept {
  detail::ChainState c(skeleton, chain, pose, model);
  c.point_bones(p);
  c.store(pose, model);
}

constexpr float kHalfTurn = 3.14159265358979F;

float signed_angle(const glm::vec3& u, const glm::vec3& v, const glm::vec3& axis) noexcept {
  return portable::atan2(glm::dot(glm::cross(u, v), axis), glm::dot(u, v));
}

glm::vec3 along(const glm::vec3& v, const glm::vec3& unit_axis) noexcept { return v - glm::dot(v, unit_axis) * unit_axis; }

// The same within limits. A hinge turns only about its axis, by the angle that brings its bone
// nearest the wanted direction; a joint whose child is a hinge first twists about its own bone so
// that the child's hinge plane holds the grandchild's wanted position (choosing, of the two twists
// that do, one that leaves the hinge's angle within its range). Stiffness and limits clamp each turn.
void to_limited_rotations(const Skeleton& skeleton, const IkChain& chain, glm::vec3* p, Pose& pose, std::span<glm::mat4> model) noexcept {
  const std::size_t n = chain.joints.size();
  const auto at = [&](std::size_t i) { return glm::vec3(model[static_cast<std::size_t>(chain.joints[i])][3]); };
  const auto hinge_axis = [&](std::size_t i) {
    return glm::normalize(model_rotation(model, chain.joints[i]) * glm::normalize(chain.limits[i].axis));
  };
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const JointLimit& limit = chain.limits[i];
    const glm::vec3 origin = at(i), child = at(i + 1);
    if (limit.kind == JointLimit::Kind::Hinge) {
      const glm::vec3 axis = hinge_axis(i);
      const float turn = signed_angle(along(child - origin, axis), along(p[i + 1] - origin, axis), axis);
      rotate_in_model_space(skeleton, chain.joints[i], portable::angle_axis(turn, axis), pose, model, &limit);
      continue;
    }
    rotate_in_model_space(skeleton, chain.joints[i], rotation_between(child - origin, p[i + 1] - origin), pose, model, &limit);
    if (i + 2 >= n || chain.limits[i + 1].kind != JointLimit::Kind::Hinge) continue;
    // The twist phi about the bone d that puts the child's hinge axis a(phi) perpendicular to w, the
    // child's wanted bone: A cos(phi) + B sin(phi) + C = 0.
    const glm::vec3 pivot = at(i + 1);
    const glm::vec3 d = glm::normalize(pivot - at(i));
    const glm::vec3 a = hinge_axis(i + 1), w = p[i + 2] - pivot, b = at(i + 2) - pivot;
    const glm::vec3 a_par = glm::dot(a, d) * d, a_perp = a - a_par;
    const float big_a = glm::dot(a_perp, w), big_b = glm::dot(glm::cross(d, a_perp), w), big_c = glm::dot(a_par, w);
    const float r = std::sqrt(big_a * big_a + big_b * big_b);
    if (!(r > 1e-9F)) continue;
    const float base = portable::atan2(big_b, big_a);
    float candidates[2];
    int count = 0;
    if (std::abs(big_c) <= r) {
      const float spread = portable::acos(std::clamp(-big_c / r, -1.0F, 1.0F));
      candidates[count++] = wrap_angle(base + spread);
      candidates[count++] = wrap_angle(base - spread);
    } else {
      candidates[count++] = wrap_angle(base + (big_c > 0.0F ? kHalfTurn : 0.0F));  // as near perpendicular as it gets
    }
    // The child's hinge angle now, and what each twist would ask of it.
    const JointLimit& hinge = chain.limits[i + 1];
    const auto cj = static_cast<std::size_t>(chain.joints[i + 1]);
    const float now = swing_twist(glm::conjugate(skeleton.rest_pose().rotation[cj]) * pose.rotation[cj], glm::normalize(hinge.axis)).twist_angle;
    float best = 0.0F, best_score = 1e30F;
    for (int c = 0; c < count; ++c) {
      const glm::quat q = portable::angle_axis(candidates[c], d);
      const glm::vec3 a2 = q * a;
      const float needed = wrap_angle(now + signed_angle(along(q * b, a2), along(w, a2), a2));
      const bool inside = needed >= hinge.min && needed <= hinge.max;
      const float score = std::abs(candidates[c]) + (inside ? 0.0F : 10.0F);
      if (score < best_score) {
        best_score = score;
        best = candidates[c];
      }
    }
    rotate_in_model_space(skeleton, chain.joints[i], portable::angle_axis(best, d), pose, model, &limit);
  }
  for (std::size_t i = 0; i < n; ++i) p[i] = at(i);
}

bool constrained(const IkChain& chain) noexcept {
  return std::any_of(chain.limits.begin(), chain.limits.end(),
                     [](const JointLimit& l) { return l.kind != JointLimit::Kind::Free || l.stiffness > 0.0F; });
}

}  // namespace

IkResult solve_fabrik_aristidou2011(const Skeleton& skeleton, const IkChain& chain, const IkGoal& goal, const IkSettings& settings, Pose& pose,
                                    std::span<glm::mat4> model) noexcept {
  IkResult r;
  const std::size_t n = chain.joints.size();
  // Positions and bone lengths on the stack for chains up to 32 joints (no allocation per solve).
  std::array<glm::vec3, 32> small_p;
  std::array<float, 32> small_d;
  std::vector<glm::vec3> big_p;
  std::vector<float> big_d;
  glm::vec3* p = small_p.data();
  float* d = small_d.data();
  if (n > small_p.size()) {
    big_p.resize(n);
    big_d.resize(n);
    p = big_p.data();
    d = big_d.data();
  }
  float reach = 0.0F;
  for (std::size_t i = 0; i < n; ++i) p[i] = glm::vec3(model[static_cast<std::size_t>(chain.joints[i])][3]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    d[i] = glm::length(p[i + 1] - p[i]);
    reach += d[i];
  }
  const glm::vec3 root = p[0], target = goal.position;
  float error = glm::length(p[n - 1] - target);
  if (error > settings.tolerance) {
    if (constrained(chain)) {
      // With limits the positions are turned into (limited) rotations after every iteration, and
      // the next iteration starts from the positions the limited pose really has.
      // The best pose seen is kept: against limits the iterations need not improve every time.
      BestPose best(chain.joints, pose, error);
      while (error > settings.tolerance && r.iterations < settings.max_iterations && best.stalled() < 10) {
        ++r.iterations;
        reach_back_limited(skeleton, chain, pose, model, p, d, n, target);
        reach_forward(p, d, n, root);
        to_limited_rotations(skeleton, chain, p, pose, model);
        error = glm::length(p[n - 1] - target);
        best.offer(pose, error);
      }
      best.restore_if_better(error, skeleton, pose, model);
    } else {
      if (glm::length(target - root) >= reach) {
        // Unreachable: every joint on the line from the root towards the target.
        for (std::size_t i = 0; i + 1 < n; ++i) p[i + 1] = toward(p[i], target, d[i]);
      } else {
        while (error > settings.tolerance && r.iterations < settings.max_iterations) {
          ++r.iterations;
          reach_once(p, d, n, root, target);
          error = glm::length(p[n - 1] - target);
        }
      }
      to_rotations(skeleton, chain, p, pose, model);
    }
  }
  orient_effector(skeleton, chain, goal, pose, model);
  measure(chain, goal, model, settings, r);
  return r;
}

}  // namespace kinema::skeleton

namespace kinema::skeleton {
namespace {

// The rotation that best carries unit directions from[i] onto to[i] (several children of one
// joint): the average of the single-child corrections, refined a few times.
glm::quat best_turn(std::span<const glm::vec3> from, std::span<const glm::vec3> to) noexcept {
  glm::quat q(1.0F, 0.0F, 0.0F, 0.0F);
  for (int pass = 0; pass < 4; ++pass) {
    glm::quat sum(0.0F, 0.0F, 0.0F, 0.0F);
    for (std::size_t i = 0; i < from.size(); ++i) {
      glm::quat c = rotation_between(q * from[i], to[i]);
      if (c.w < 0.0F) c = -c;
      sum = glm::quat(sum.w + c.w, sum.x + c.x, sum.y + c.y, sum.z + c.z);
    }
    if (!(glm::length(sum) > 0.0F)) break;
    q = glm::normalize(glm::normalize(sum) * q);
  }
  return q;
}

}  // namespace

IkResult solve_fabrik_tree_aristidou2011(const Skeleton& skeleton, std::span<const IkEffector> effectors, const IkSettings& settings,
                                         Pose& pose, std::span<glm::mat4> model) {
  IkResult r;
  if (effectors.empty()) return r;
  const int root = effectors[0].chain.joints[0];
  // The tree: the union of the chains, in skeleton (depth-first) order, each joint's limit, and
  // which joints are effectors with which target.
  std::vector<int> joints;
  std::vector<const JointLimit*> limit_of(skeleton.joint_count(), nullptr);
  std::vector<int> goal_of(skeleton.joint_count(), -1);
  for (std::size_t k = 0; k < effectors.size(); ++k) {
    const IkChain& c = effectors[k].chain;
    for (std::size_t i = 0; i < c.joints.size(); ++i) {
      joints.push_back(c.joints[i]);
      if (c.limit(i) != nullptr) limit_of[static_cast<std::size_t>(c.joints[i])] = c.limit(i);
    }
    goal_of[static_cast<std::size_t>(c.joints.back())] = static_cast<int>(k);
  }
  std::sort(joints.begin(), joints.end());
  joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
  std::vector<char> in_tree(skeleton.joint_count(), 0);
  for (const int j : joints) in_tree[static_cast<std::size_t>(j)] = 1;
  const auto parent = [&](int j) { return skeleton.parents()[static_cast<std::size_t>(j)]; };
  std::vector<glm::vec3> p(skeleton.joint_count()), sum(skeleton.joint_count());
  std::vector<int> count(skeleton.joint_count());
  std::vector<float> length(skeleton.joint_count(), 0.0F);  // bone from the parent
  for (const int j : joints) {
    if (j != root) length[static_cast<std::size_t>(j)] = glm::length(glm::vec3(model[static_cast<std::size_t>(j)][3] - model[static_cast<std::size_t>(parent(j))][3]));
  }
  const glm::vec3 base(model[static_cast<std::size_t>(root)][3]);
  measure(effectors, model, settings, r);
  BestPose best(joints, pose, r.error);
  std::vector<glm::vec3> from, to;
  while (r.error > settings.tolerance && r.iterations < settings.max_iterations && best.stalled() < 5) {
    ++r.iterations;
    for (const int j : joints) p[static_cast<std::size_t>(j)] = glm::vec3(model[static_cast<std::size_t>(j)][3]);
    // Backward: children before parents (reverse depth-first order); effectors on their targets,
    // every other joint at the centroid of what its branches ask for.
    for (const int j : joints) {
      sum[static_cast<std::size_t>(j)] = glm::vec3(0.0F);
      count[static_cast<std::size_t>(j)] = 0;
    }
    for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
      const auto j = static_cast<std::size_t>(*it);
      if (goal_of[j] >= 0) {
        p[j] = effectors[static_cast<std::size_t>(goal_of[j])].goal.position;
      } else if (count[j] > 0) {
        p[j] = sum[j] / static_cast<float>(count[j]);
      }
      if (*it == root) break;
      const auto q = static_cast<std::size_t>(parent(*it));
      sum[q] += toward(p[j], p[q], length[j]);
      ++count[q];
    }
    // Forward: the root back in its place, each joint out along its bone.
    p[static_cast<std::size_t>(root)] = base;
    for (const int j : joints) {
      if (j != root) p[static_cast<std::size_t>(j)] = toward(p[static_cast<std::size_t>(parent(j))], p[static_cast<std::size_t>(j)], length[static_cast<std::size_t>(j)]);
    }
    // Positions to rotations from the root: each joint turned to carry its children in the tree
    // onto their new positions.
    for (const int j : joints) {
      const auto jj = static_cast<std::size_t>(j);
      const glm::vec3 origin(model[jj][3]);
      from.clear();
      to.clear();
      for (int c = j + 1; c < skeleton.subtree_end(jj); ++c) {
        if (!in_tree[static_cast<std::size_t>(c)] || parent(c) != j) continue;
        const glm::vec3 now = glm::vec3(model[static_cast<std::size_t>(c)][3]) - origin, wanted = p[static_cast<std::size_t>(c)] - origin;
        if (glm::length(now) > 0.0F && glm::length(wanted) > 0.0F) {
          from.push_back(glm::normalize(now));
          to.push_back(glm::normalize(wanted));
        }
      }
      if (from.empty()) continue;
      const glm::quat turn = from.size() == 1 ? rotation_between(from[0], to[0]) : best_turn(from, to);
      rotate_in_model_space(skeleton, j, turn, pose, model, limit_of[jj]);
    }
    measure(effectors, model, settings, r);
    best.offer(pose, r.error);
  }
  best.restore_if_better(r.error, skeleton, pose, model);
  for (const IkEffector& f : effectors) orient_effector(skeleton, f.chain, f.goal, pose, model);
  measure(effectors, model, settings, r);
  return r;
}

}  // namespace kinema::skeleton
