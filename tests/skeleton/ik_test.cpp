// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik.h"

#include <cmath>

#include <gtest/gtest.h>

#include "kinema/core/random.h"
#include "kinema/skeleton/ik_ccd_wang1991.h"
#include "kinema/skeleton/ik_fabrik_aristidou2011.h"
#include "kinema/skeleton/ik_two_bone.h"
#include "kinema/skeleton/pose.h"

namespace kinema::skeleton {
namespace {

// A straight chain of `joints` joints up +y, bones of `bone` metres (the effector is the last joint).
Skeleton straight_chain(int joints, float bone) {
  RawSkeleton raw;
  for (int i = 0; i < joints; ++i) {
    RawJoint j;
    j.name = "j";  // (not "j" + std::to_string(i): GCC 12's false -Wrestrict at -O3, its bug 105329)
    j.name += std::to_string(i);
    j.parent = i - 1;
    j.rest.translation = i == 0 ? glm::vec3(0.0F) : glm::vec3(0.0F, bone, 0.0F);
    raw.joints.push_back(j);
  }
  return Skeleton::build(raw).value();
}

std::vector<int> all_joints(const Skeleton& s) {
  std::vector<int> chain(s.joint_count());
  for (std::size_t i = 0; i < chain.size(); ++i) chain[i] = static_cast<int>(i);
  return chain;
}

glm::vec3 random_in_ball(Pcg32& rng, float radius) {
  for (;;) {
    const glm::vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (glm::dot(p, p) <= 1.0F) return p * radius;
  }
}

using Solver = IkResult (*)(const Skeleton&, std::span<const int>, const glm::vec3&, const IkSettings&, Pose&, std::span<glm::mat4>) noexcept;

// On random targets (reachable and not): `reached` is exactly error <= tolerance, and the error is
// the effector's distance measured again from the returned pose by forward kinematics.
void expect_truthful(Solver solve, const char* name, int at_least_reached) {
  const Skeleton s = straight_chain(10, 0.1F);  // reach 0.9 m
  const std::vector<int> chain = all_joints(s);
  ASSERT_TRUE(validate_chain(s, chain));
  Pcg32 rng(2011);
  IkSettings settings;
  settings.tolerance = 1e-3F;
  int reached = 0;
  std::vector<glm::mat4> model(s.joint_count()), check(s.joint_count());
  for (int i = 0; i < 10000; ++i) {
    Pose pose = s.rest_pose();
    local_to_model(s, pose, model);
    const glm::vec3 target = random_in_ball(rng, 1.2F);
    const IkResult r = solve(s, chain, target, settings, pose, model);
    local_to_model(s, pose, check);
    const float measured = glm::length(glm::vec3(check[9][3]) - target);
    ASSERT_NEAR(r.error, measured, 1e-5F) << name << " target " << i;
    ASSERT_EQ(r.reached, measured <= settings.tolerance) << name << " target " << i;
    ASSERT_LE(r.iterations, settings.max_iterations);
    // Bone lengths are kept.
    for (std::size_t j = 1; j < s.joint_count(); ++j) ASSERT_NEAR(glm::length(glm::vec3(check[j][3] - check[j - 1][3])), 0.1F, 1e-5F);
    reached += r.reached ? 1 : 0;
  }
  // About 0.9^3 / 1.2^3 = 42% of the ball is within reach (about 4200 targets). FABRIK reaches nearly
  // all of them in its 100 sweeps; CCD converges slowly near the root and reaches about 3100.
  EXPECT_GT(reached, at_least_reached) << name;
  EXPECT_LT(reached, 4400) << name;
}

TEST(IkCcdWang1991, ReportsReachedExactlyWhenTheErrorIsWithinTolerance) { expect_truthful(&solve_ccd_wang1991, "CCD", 2900); }
TEST(IkFabrikAristidou2011, ReportsReachedExactlyWhenTheErrorIsWithinTolerance) {
  expect_truthful(&solve_fabrik_aristidou2011, "FABRIK", 3800);
}

TEST(IkFabrikAristidou2011, LaysTheChainStraightTowardsAnUnreachableTarget) {
  const Skeleton s = straight_chain(10, 0.1F);
  const std::vector<int> chain = all_joints(s);
  Pcg32 rng(5);
  for (int i = 0; i < 100; ++i) {
    Pose pose = s.rest_pose();
    std::vector<glm::mat4> model(s.joint_count());
    local_to_model(s, pose, model);
    glm::vec3 target = random_in_ball(rng, 1.0F);
    target = glm::normalize(target) * (0.9F + 0.5F * rng.uniform_float() + 0.01F);
    const IkResult r = solve_fabrik_aristidou2011(s, chain, target, IkSettings{}, pose, model);
    EXPECT_FALSE(r.reached);
    EXPECT_NEAR(r.error, glm::length(target) - 0.9F, 1e-5F);
    const glm::vec3 dir = glm::normalize(target);
    for (std::size_t j = 0; j < s.joint_count(); ++j) {
      const glm::vec3 p(model[j][3]);
      EXPECT_NEAR(glm::length(p - dir * glm::dot(p, dir)), 0.0F, 1e-5F) << "joint " << j << " off the line";
      EXPECT_NEAR(glm::dot(p, dir), 0.1F * static_cast<float>(j), 1e-5F);
    }
  }
}

TEST(IkCcdWang1991, StretchesTowardsAnUnreachableTargetAndSaysItDidNotReach) {
  const Skeleton s = straight_chain(10, 0.1F);
  const std::vector<int> chain = all_joints(s);
  Pose pose = s.rest_pose();
  std::vector<glm::mat4> model(s.joint_count());
  local_to_model(s, pose, model);
  const glm::vec3 target(1.0F, 0.8F, 0.0F);  // 1.28 m away, reach 0.9
  IkSettings settings;
  settings.max_iterations = 500;
  const IkResult r = solve_ccd_wang1991(s, chain, target, settings, pose, model);
  EXPECT_FALSE(r.reached);
  EXPECT_GE(r.error, glm::length(target) - 0.9F - 1e-5F);
  EXPECT_LT(r.error, glm::length(target) - 0.9F + 2e-3F);
}

TEST(IkChain, NamesWhatIsWrongWithAChain) {
  const Skeleton s = straight_chain(4, 0.1F);
  const std::vector<int> skip = {0, 2};
  EXPECT_EQ(validate_chain(s, skip).error().message, "chain[1]: joint 2's parent is not chain[0] (joint 0)");
  const std::vector<int> out = {0, 7};
  EXPECT_EQ(validate_chain(s, out).error().message, "chain[1]: joint 7 is out of range (the skeleton has 4)");
  const std::vector<int> one = {0};
  EXPECT_EQ(validate_chain(s, one).error().message, "chain: expected at least two joints, found 1");
}

// A leg: hip at the origin, knee 0.45 m below, ankle 0.4 m below that, bent a little forward.
Skeleton leg() {
  RawSkeleton raw;
  RawJoint hip;
  hip.name = "hip";
  RawJoint knee;
  knee.name = "knee";
  knee.parent = 0;
  knee.rest.translation = glm::vec3(0.0F, -0.45F, 0.0F);
  knee.rest.rotation = glm::angleAxis(0.2F, glm::vec3(1, 0, 0));
  RawJoint ankle;
  ankle.name = "ankle";
  ankle.parent = 1;
  ankle.rest.translation = glm::vec3(0.0F, -0.4F, 0.0F);
  raw.joints = {hip, knee, ankle};
  return Skeleton::build(raw).value();
}

TEST(IkTwoBone, ReachesEveryReachableTargetTo1e6WithTheKneeTowardsThePole) {
  const Skeleton s = leg();
  Pcg32 rng(1);
  TwoBoneSettings settings;
  settings.pole = glm::vec3(0.0F, 0.0F, 1.0F);
  for (int i = 0; i < 10000; ++i) {
    Pose pose = s.rest_pose();
    std::vector<glm::mat4> model(3);
    local_to_model(s, pose, model);
    glm::vec3 target = random_in_ball(rng, 0.85F);
    const float d = glm::length(target);
    if (d < 0.06F || d > 0.849F) continue;  // within [|a - b|, a + b] with room for float
    const IkResult r = solve_two_bone(s, 0, 1, 2, target, settings, pose, model);
    ASSERT_TRUE(r.reached) << "target " << i << " at " << d << " m: error " << r.error;
    ASSERT_LT(r.error, 1e-6F);
    // The knee lies on the pole's side of the hip-target line.
    const glm::vec3 n = target / d;
    const glm::vec3 knee(model[1][3]);
    const glm::vec3 off = knee - glm::dot(knee, n) * n;
    const glm::vec3 pole_off = settings.pole - glm::dot(settings.pole, n) * n;
    if (glm::length(pole_off) > 0.1F && glm::length(off) > 1e-3F) {
      ASSERT_GT(glm::dot(off, pole_off), 0.0F) << "target " << i;
    }
    ASSERT_NEAR(glm::length(knee), 0.45F, 1e-5F);
  }
}

TEST(IkTwoBone, SoftensContinuouslyNearFullReach) {
  // soft_reach: the identity below the softening start, C1 there, increasing, below the reach.
  const float reach = 0.85F, soften = 0.9F;
  float previous = 0.0F;
  for (int i = 1; i <= 2000; ++i) {
    const float d = 1.2F * static_cast<float>(i) / 2000.0F;
    const float s = soft_reach(d, reach, soften);
    if (d <= soften * reach) {
      EXPECT_FLOAT_EQ(s, d);
    }
    EXPECT_GT(s, previous);
    EXPECT_LT(s, reach);
    EXPECT_LT(s - previous, 1.2F / 2000.0F + 1e-6F);  // slope at most 1: no jump
    previous = s;
  }
  // On the leg: moving the target out through full reach moves the ankle continuously, and the
  // solver says it did not reach once softening holds the ankle short of the target.
  const Skeleton sk = leg();
  TwoBoneSettings settings;
  settings.soften = soften;
  glm::vec3 last(0.0F);
  for (int i = 0; i <= 200; ++i) {
    const float d = 0.6F + 0.4F * static_cast<float>(i) / 200.0F;
    Pose pose = sk.rest_pose();
    std::vector<glm::mat4> model(3);
    local_to_model(sk, pose, model);
    const glm::vec3 target = glm::normalize(glm::vec3(0.3F, -1.0F, 0.2F)) * d;
    const IkResult r = solve_two_bone(sk, 0, 1, 2, target, settings, pose, model);
    const glm::vec3 ankle(model[2][3]);
    EXPECT_NEAR(glm::length(ankle), soft_reach(d, 0.85F, soften), 2e-5F);
    EXPECT_EQ(r.reached, d <= soften * 0.85F || r.error <= settings.tolerance);
    if (i > 0) {
      EXPECT_LT(glm::length(ankle - last), 0.003F) << "a jump at " << d;
    }
    last = ankle;
  }
}

}  // namespace
}  // namespace kinema::skeleton
