// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/skeleton/ik.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include <gtest/gtest.h>

#include "kinema/core/random.h"
#include "kinema/skeleton/ik_aim.h"
#include "kinema/skeleton/ik_ccd_wang1991.h"
#include "kinema/skeleton/ik_chain_file.h"
#include "kinema/skeleton/ik_dls_wampler1986.h"
#include "kinema/skeleton/ik_fabrik_aristidou2011.h"
#include "kinema/skeleton/ik_jacobian_transpose_wolovich1984.h"
#include "kinema/skeleton/ik_recipes.h"
#include "kinema/skeleton/ik_sdls_buss2005.h"
#include "kinema/skeleton/ik_solvers.h"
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

float uf(Pcg32& rng, float lo, float hi) { return static_cast<float>(rng.uniform(lo, hi)); }

glm::vec3 random_in_ball(Pcg32& rng, float radius) {
  for (;;) {
    const glm::vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (glm::dot(p, p) <= 1.0F) return p * radius;
  }
}

using Solver = IkChainSolver;

// On random targets (reachable and not): `reached` is exactly error <= tolerance, and the error is
// the effector's distance measured again from the returned pose by forward kinematics.
void expect_truthful(Solver solve, const char* name, int at_least_reached) {
  const Skeleton s = straight_chain(10, 0.1F);  // reach 0.9 m
  const std::vector<int> joints = all_joints(s);
  const IkChain chain{joints};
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
  std::printf("%s reached %d of 10000 random targets\n", name, reached);
  EXPECT_GT(reached, at_least_reached) << name;
  EXPECT_LT(reached, 4400) << name;
}

TEST(IkCcdWang1991, ReportsReachedExactlyWhenTheErrorIsWithinTolerance) { expect_truthful(&solve_ccd_wang1991, "CCD", 2900); }
TEST(IkFabrikAristidou2011, ReportsReachedExactlyWhenTheErrorIsWithinTolerance) {
  expect_truthful(&solve_fabrik_aristidou2011, "FABRIK", 3800);
}
TEST(IkJacobianTransposeWolovich1984, ReportsReachedExactlyWhenTheErrorIsWithinTolerance) {
  expect_truthful(&solve_jacobian_transpose_wolovich1984, "Jacobian transpose", 2800);
}
// The damped methods reach every reachable target but the few within a millimetre of full reach.
TEST(IkDlsWampler1986, ReportsReachedExactlyWhenTheErrorIsWithinTolerance) { expect_truthful(&solve_dls_wampler1986, "DLS", 4200); }
TEST(IkSdlsBuss2005, ReportsReachedExactlyWhenTheErrorIsWithinTolerance) { expect_truthful(&solve_sdls_buss2005, "SDLS", 4200); }

TEST(IkFabrikAristidou2011, LaysTheChainStraightTowardsAnUnreachableTarget) {
  const Skeleton s = straight_chain(10, 0.1F);
  const std::vector<int> joints = all_joints(s);
  const IkChain chain{joints};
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
  const std::vector<int> joints = all_joints(s);
  const IkChain chain{joints};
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
  EXPECT_EQ(validate_chain(s, IkChain{skip}).error().message, "chain[1]: joint 2's parent is not chain[0] (joint 0)");
  const std::vector<int> out = {0, 7};
  EXPECT_EQ(validate_chain(s, IkChain{out}).error().message, "chain[1]: joint 7 is out of range (the skeleton has 4)");
  const std::vector<int> one = {0};
  EXPECT_EQ(validate_chain(s, IkChain{one}).error().message, "chain: expected at least two joints, found 1");
}

constexpr std::array<int, 3> kLeg = {0, 1, 2};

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
    const IkResult r = solve_two_bone(s, IkChain{kLeg}, target, settings, pose, model);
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
    const IkResult r = solve_two_bone(sk, IkChain{kLeg}, target, settings, pose, model);
    const glm::vec3 ankle(model[2][3]);
    EXPECT_NEAR(glm::length(ankle), soft_reach(d, 0.85F, soften), 2e-5F);
    EXPECT_EQ(r.reached, d <= soften * 0.85F || r.error <= settings.tolerance);
    if (i > 0) {
      EXPECT_LT(glm::length(ankle - last), 0.003F) << "a jump at " << d;
    }
    last = ankle;
  }
}

// Random limits of every kind on a 6-joint chain bent at rest (so that no joint starts at a limit's
// edge by accident): hinges about random axes with random ranges, elliptical ball cones with twist
// ranges, stiffness on some.
struct LimitedChain {
  Skeleton skeleton;
  std::vector<int> joints;
  std::vector<JointLimit> limits;
};

LimitedChain random_limited_chain(Pcg32& rng) {
  LimitedChain c;
  RawSkeleton raw;
  for (int i = 0; i < 6; ++i) {
    RawJoint j;
    j.name = "j";
    j.name += std::to_string(i);
    j.parent = i - 1;
    j.rest.translation = i == 0 ? glm::vec3(0.0F) : glm::vec3(0.0F, 0.15F, 0.0F);
    j.rest.rotation = glm::angleAxis(uf(rng, -0.3F, 0.3F), glm::normalize(glm::vec3(uf(rng, -1, 1), uf(rng, -1, 1), 1.0F)));
    raw.joints.push_back(j);
    c.joints.push_back(i);
    JointLimit l;
    switch (rng.next_u32() % 3) {
      case 0: break;
      case 1: {
        l.kind = JointLimit::Kind::Hinge;
        l.axis = glm::normalize(glm::vec3(uf(rng, -1, 1), uf(rng, -0.2F, 0.2F), uf(rng, -1, 1)));
        l.min = uf(rng, -2.0F, 0.0F);
        l.max = uf(rng, 0.0F, 2.0F);
        break;
      }
      default: {
        l.kind = JointLimit::Kind::Ball;
        l.axis = glm::vec3(0.0F, 1.0F, 0.0F);
        l.up = glm::vec3(1.0F, 0.0F, 0.0F);
        l.swing = glm::vec2(uf(rng, 0.1F, 1.2F), uf(rng, 0.1F, 1.2F));
        l.twist_min = uf(rng, -1.0F, 0.0F);
        l.twist_max = uf(rng, 0.0F, 1.0F);
      }
    }
    if (rng.uniform_float() < 0.3F) l.stiffness = uf(rng, 0.0F, 0.8F);
    c.limits.push_back(l);
  }
  c.skeleton = Skeleton::build(raw).value();
  return c;
}

TEST(IkLimits, NoSolverEverLeavesAJointLimit) {
  const std::pair<Solver, const char*> solvers[] = {{&solve_ccd_wang1991, "CCD"},
                                                    {&solve_fabrik_aristidou2011, "FABRIK"},
                                                    {&solve_jacobian_transpose_wolovich1984, "Jacobian transpose"},
                                                    {&solve_dls_wampler1986, "DLS"},
                                                    {&solve_sdls_buss2005, "SDLS"}};
  Pcg32 rng(1986);
  float worst = 0.0F;
  int reached = 0, solves = 0;
  std::array<int, 5> by_solver{};
  for (int c = 0; c < 40; ++c) {
    const LimitedChain lc = random_limited_chain(rng);
    const IkChain chain(lc.joints, lc.limits);
    ASSERT_TRUE(validate_chain(lc.skeleton, chain));
    std::vector<glm::mat4> model(6), check(6);
    for (int t = 0; t < 25; ++t) {
      const glm::vec3 target = random_in_ball(rng, 0.8F);
      const bool orient = t % 5 == 0;
      const IkGoal goal = orient ? IkGoal(target, glm::normalize(glm::quat(uf(rng, -1, 1), uf(rng, -1, 1), uf(rng, -1, 1), 1.0F)))
                                 : IkGoal(target);
      for (std::size_t k = 0; k < 5; ++k) {
        const auto& [solve, name] = solvers[k];
        Pose pose = lc.skeleton.rest_pose();
        local_to_model(lc.skeleton, pose, model);
        IkSettings settings;
        const IkResult r = solve(lc.skeleton, chain, goal, settings, pose, model);
        for (std::size_t j = 0; j < 6; ++j) {
          const float excess = limit_excess(lc.limits[j], lc.skeleton.rest_pose().rotation[j], pose.rotation[j]);
          worst = std::max(worst, excess);
          ASSERT_LE(excess, 1e-4F) << name << ": chain " << c << " target " << t << " joint " << j;
        }
        // Still truthful.
        local_to_model(lc.skeleton, pose, check);
        ASSERT_NEAR(r.error, glm::length(glm::vec3(check[5][3]) - target), 1e-5F) << name;
        ASSERT_EQ(r.reached, r.error <= settings.tolerance && r.angular_error <= settings.angular_tolerance) << name;
        reached += r.reached ? 1 : 0;
        by_solver[k] += r.reached ? 1 : 0;
        ++solves;
      }
    }
  }
  std::printf("limits: worst excess %.2e rad; %d of %d limited solves reached (CCD %d, FABRIK %d, JT %d, DLS %d, SDLS %d of %d)\n",
              worst, reached, solves, by_solver[0], by_solver[1], by_solver[2], by_solver[3], by_solver[4], solves / 5);
  EXPECT_GT(reached, solves / 10);  // limited chains still reach a fair share of the targets
}

// Targets that a pose within the limits reaches (so each is reachable): the FABRIK paper's
// constraint in the backward pass keeps the chain inside its cones instead of fighting them.
TEST(IkLimits, FabrikReachesTargetsThatAPoseWithinTheConesReaches) {
  Pcg32 rng(2011);
  int reached = 0, solves = 0;
  for (int c = 0; c < 20; ++c) {
    LimitedChain lc = random_limited_chain(rng);
    for (auto& l : lc.limits) {  // cones only: every joint a ball, no stiffness
      l = JointLimit{};
      l.kind = JointLimit::Kind::Ball;
      l.swing = glm::vec2(uf(rng, 0.3F, 0.9F), uf(rng, 0.3F, 0.9F));
      l.twist_min = -0.5F;
      l.twist_max = 0.5F;
    }
    const IkChain chain(lc.joints, lc.limits);
    std::vector<glm::mat4> model(6);
    for (int t = 0; t < 20; ++t) {
      Pose pose = lc.skeleton.rest_pose();
      for (std::size_t j = 0; j < 6; ++j) {
        const glm::quat random = glm::normalize(glm::quat(1.0F, uf(rng, -1, 1), uf(rng, -1, 1), uf(rng, -1, 1)));
        pose.rotation[j] = clamp_to_limit(lc.limits[j], lc.skeleton.rest_pose().rotation[j], pose.rotation[j] * random);
      }
      local_to_model(lc.skeleton, pose, model);
      const glm::vec3 target(model[5][3]);
      pose = lc.skeleton.rest_pose();
      local_to_model(lc.skeleton, pose, model);
      IkSettings settings;
      const IkResult r = solve_fabrik_aristidou2011(lc.skeleton, chain, target, settings, pose, model);
      reached += r.reached ? 1 : 0;
      ++solves;
    }
  }
  std::printf("FABRIK within cones: %d of %d reachable targets reached\n", reached, solves);
  EXPECT_GE(reached, solves * 17 / 20);  // 369 of 400 here; 264 without the backward constraint
}

TEST(IkLimits, TwoBoneClampsTheKneeAndSaysItDidNotReach) {
  const Skeleton s = leg();
  // The knee may bend only 0.5 rad either way of its rest about x; a target that needs more is missed.
  std::array<JointLimit, 3> limits{};
  limits[1].kind = JointLimit::Kind::Hinge;
  limits[1].axis = glm::vec3(1.0F, 0.0F, 0.0F);
  limits[1].min = -0.5F;
  limits[1].max = 0.5F;
  const IkChain chain(kLeg, limits);
  ASSERT_TRUE(validate_chain(s, chain));
  Pose pose = s.rest_pose();
  std::vector<glm::mat4> model(3);
  local_to_model(s, pose, model);
  const IkResult r = solve_two_bone(s, chain, glm::vec3(0.0F, -0.2F, 0.1F), TwoBoneSettings{}, pose, model);
  EXPECT_FALSE(r.reached);
  EXPECT_GT(r.error, 0.1F);
  EXPECT_LE(limit_excess(limits[1], s.rest_pose().rotation[1], pose.rotation[1]), 1e-5F);
}

TEST(JointLimit, SwingTimesTwistIsTheRotationAndTheTwistTurnsAboutTheAxis) {
  Pcg32 rng(7);
  for (int i = 0; i < 1000; ++i) {
    const glm::quat q = glm::normalize(glm::quat(uf(rng, -1, 1), uf(rng, -1, 1), uf(rng, -1, 1), uf(rng, -1, 1)));
    const glm::vec3 axis = glm::normalize(glm::vec3(uf(rng, -1, 1), uf(rng, -1, 1), uf(rng, -1, 1)));
    const SwingTwist st = swing_twist(q, axis);
    EXPECT_LT(angle_between(st.swing * st.twist, q), 1e-5F);
    // The swing moves the axis as q does; the twist leaves it where it is.
    EXPECT_LT(glm::length(st.swing * axis - q * axis), 1e-5F);
    EXPECT_LT(glm::length(st.twist * axis - axis), 1e-5F);
    EXPECT_NEAR(std::abs(glm::dot(glm::vec3(st.swing.x, st.swing.y, st.swing.z), axis)), 0.0F, 1e-5F);
    EXPECT_LT(angle_between(glm::angleAxis(st.twist_angle, axis), st.twist), 1e-5F);
  }
}

TEST(JointLimit, ClampsToTheHingeRangeTheEllipseAndTheTwistRange) {
  const glm::quat rest(1.0F, 0.0F, 0.0F, 0.0F);
  JointLimit hinge;
  hinge.kind = JointLimit::Kind::Hinge;
  hinge.axis = glm::vec3(0.0F, 0.0F, 1.0F);
  hinge.min = -0.5F;
  hinge.max = 1.0F;
  // Inside: unchanged. Past max: max. A swing off the axis is dropped.
  EXPECT_LT(angle_between(clamp_to_limit(hinge, rest, glm::angleAxis(0.7F, glm::vec3(0, 0, 1))), glm::angleAxis(0.7F, glm::vec3(0, 0, 1))), 1e-6F);
  EXPECT_LT(angle_between(clamp_to_limit(hinge, rest, glm::angleAxis(1.4F, glm::vec3(0, 0, 1))), glm::angleAxis(1.0F, glm::vec3(0, 0, 1))), 1e-6F);
  EXPECT_NEAR(limit_excess(hinge, rest, glm::angleAxis(1.4F, glm::vec3(0, 0, 1))), 0.4F, 1e-5F);
  EXPECT_NEAR(limit_excess(hinge, rest, glm::angleAxis(0.3F, glm::vec3(1, 0, 0))), 0.3F, 1e-5F);
  // Past the far side of the circle (-3 rad is nearer -0.5 than 1.0 going round): the nearer end.
  EXPECT_LT(angle_between(clamp_to_limit(hinge, rest, glm::angleAxis(-2.0F, glm::vec3(0, 0, 1))), glm::angleAxis(-0.5F, glm::vec3(0, 0, 1))), 1e-6F);
  EXPECT_LT(angle_between(clamp_to_limit(hinge, rest, glm::angleAxis(2.5F, glm::vec3(0, 0, 1))), glm::angleAxis(1.0F, glm::vec3(0, 0, 1))), 1e-6F);
  // An elliptical cone about y: 0.4 rad about x (up), 0.8 about z (axis x up = y x x = -z).
  JointLimit ball;
  ball.kind = JointLimit::Kind::Ball;
  ball.axis = glm::vec3(0.0F, 1.0F, 0.0F);
  ball.up = glm::vec3(1.0F, 0.0F, 0.0F);
  ball.swing = glm::vec2(0.4F, 0.8F);
  ball.twist_min = -0.2F;
  ball.twist_max = 0.3F;
  EXPECT_LT(limit_excess(ball, rest, glm::angleAxis(0.39F, glm::vec3(1, 0, 0))), 1e-6F);
  EXPECT_NEAR(limit_excess(ball, rest, glm::angleAxis(0.5F, glm::vec3(1, 0, 0))), 0.1F, 1e-5F);
  EXPECT_LT(limit_excess(ball, rest, glm::angleAxis(0.79F, glm::vec3(0, 0, 1))), 1e-6F);
  EXPECT_NEAR(limit_excess(ball, rest, glm::angleAxis(0.9F, glm::vec3(0, 0, 1))), 0.1F, 1e-5F);
  // Half way between the axes the ellipse's edge is at 1 / sqrt(1/0.4^2 + 1/0.8^2) * sqrt(2) per axis.
  const float edge = std::sqrt(2.0F) / std::sqrt(1.0F / 0.16F + 1.0F / 0.64F);
  const glm::vec3 diagonal = glm::normalize(glm::vec3(1, 0, 1));
  EXPECT_NEAR(limit_excess(ball, rest, glm::angleAxis(edge + 0.05F, diagonal)), 0.05F, 1e-4F);
  EXPECT_LT(limit_excess(ball, rest, glm::angleAxis(edge - 0.01F, diagonal)), 1e-6F);
  // The twist about y within [-0.2, 0.3].
  EXPECT_NEAR(limit_excess(ball, rest, glm::angleAxis(0.5F, glm::vec3(0, 1, 0))), 0.2F, 1e-5F);
  EXPECT_LT(angle_between(clamp_to_limit(ball, rest, glm::angleAxis(-0.6F, glm::vec3(0, 1, 0))), glm::angleAxis(-0.2F, glm::vec3(0, 1, 0))), 1e-6F);
  // Relative to the rest rotation: a joint at rest is inside whatever its rest is.
  const glm::quat bent = glm::angleAxis(1.3F, glm::vec3(0, 0, 1));
  EXPECT_LT(limit_excess(ball, bent, bent), 1e-6F);
}

TEST(JointLimit, NamesTheFieldThatIsWrong) {
  JointLimit l;
  l.kind = JointLimit::Kind::Hinge;
  l.min = 1.0F;
  l.max = 0.5F;
  EXPECT_EQ(validate(l).error().message, "min: 1.000000 is above max 0.500000");
  l.kind = JointLimit::Kind::Ball;
  l.twist_min = 0.4F;
  l.twist_max = 0.1F;
  EXPECT_EQ(validate(l).error().message, "twist_min: 0.400000 is above twist_max 0.100000");
  l.twist_min = 0.0F;
  l.up = l.axis;
  EXPECT_EQ(validate(l).error().message, "up: expected a finite direction not along the axis");
  l.up = glm::vec3(1, 0, 0);
  l.swing.y = std::nanf("");
  EXPECT_EQ(validate(l).error().message, "swing[1]: expected a half angle from 0 to pi (radians)");
  l.swing.y = 0.5F;
  l.stiffness = 2.0F;
  EXPECT_EQ(validate(l).error().message, "stiffness: expected a number from 0 to 1");
  // In a chain the error says which joint.
  const Skeleton s = straight_chain(3, 0.1F);
  const std::vector<int> joints = all_joints(s);
  std::vector<JointLimit> limits(3);
  limits[2] = l;
  EXPECT_EQ(validate_chain(s, IkChain(joints, limits)).error().message, "limits[2]: stiffness: expected a number from 0 to 1");
  limits.pop_back();
  EXPECT_EQ(validate_chain(s, IkChain(joints, limits)).error().message, "limits: expected one per joint (3), found 2");
}

// A goal made from a random pose of the chain itself: always reachable, position and orientation.
TEST(IkOrientation, JacobianSolversReachPositionAndOrientationTogether) {
  const Skeleton s = straight_chain(8, 0.1F);
  const std::vector<int> joints = all_joints(s);
  const IkChain chain{joints};
  Pcg32 rng(2005);
  std::vector<glm::mat4> model(8);
  int dls = 0, sdls = 0;
  for (int i = 0; i < 300; ++i) {
    Pose wanted = s.rest_pose();
    for (auto& q : wanted.rotation) q = glm::angleAxis(uf(rng, 0.0F, 0.6F), glm::normalize(glm::vec3(uf(rng, -1, 1), uf(rng, -1, 1), uf(rng, -1, 1))));
    local_to_model(s, wanted, model);
    const IkGoal goal(glm::vec3(model[7][3]), model_rotation(model, 7));
    for (Solver solve : {Solver(&solve_dls_wampler1986), Solver(&solve_sdls_buss2005)}) {
      Pose pose = s.rest_pose();
      local_to_model(s, pose, model);
      const IkResult r = solve(s, chain, goal, IkSettings{}, pose, model);
      ASSERT_NEAR(r.angular_error, angle_between(model_rotation(model, 7), *goal.orientation), 1e-5F);
      (solve == Solver(&solve_dls_wampler1986) ? dls : sdls) += r.reached ? 1 : 0;
    }
    // The position solvers give the effector joint the orientation itself (it is free here).
    Pose pose = s.rest_pose();
    local_to_model(s, pose, model);
    const IkResult f = solve_fabrik_aristidou2011(s, chain, goal, IkSettings{}, pose, model);
    ASSERT_LT(f.angular_error, 1e-5F);
  }
  std::printf("orientation goals reached: DLS %d, SDLS %d of 300\n", dls, sdls);
  EXPECT_GT(dls, 270);
  EXPECT_GT(sdls, 270);
}

// A Y: a trunk of three joints, then two branches of three; each tip has its own goal, both made from
// one random pose (so both can be met at once).
TEST(IkEffectors, TwoBranchesOfATreeReachTheirGoalsTogether) {
  RawSkeleton raw;
  const auto add = [&](const char* name, int parent, glm::vec3 t) {
    RawJoint j;
    j.name = name;
    j.parent = parent;
    j.rest.translation = t;
    raw.joints.push_back(j);
  };
  add("root", -1, glm::vec3(0.0F));
  add("trunk1", 0, glm::vec3(0, 0.2F, 0));
  add("fork", 1, glm::vec3(0, 0.2F, 0));
  add("left1", 2, glm::vec3(-0.1F, 0.15F, 0));
  add("left2", 3, glm::vec3(0, 0.15F, 0));
  add("left_tip", 4, glm::vec3(0, 0.15F, 0));
  add("right1", 2, glm::vec3(0.1F, 0.15F, 0));
  add("right2", 6, glm::vec3(0, 0.15F, 0));
  add("right_tip", 7, glm::vec3(0, 0.15F, 0));
  const Skeleton s = Skeleton::build(raw).value();
  const std::vector<int> left = {0, 1, 2, 3, 4, 5}, right = {0, 1, 2, 6, 7, 8};
  Pcg32 rng(11);
  std::vector<glm::mat4> model(9), check(9);
  int both = 0, fabrik_both = 0;
  for (int i = 0; i < 200; ++i) {
    Pose wanted = s.rest_pose();
    for (auto& q : wanted.rotation) q = glm::angleAxis(uf(rng, 0.0F, 0.5F), glm::normalize(glm::vec3(uf(rng, -1, 1), uf(rng, -1, 1), uf(rng, -1, 1))));
    local_to_model(s, wanted, model);
    const std::array<IkEffector, 2> effectors = {IkEffector{IkChain(left), IkGoal(glm::vec3(model[5][3])), 1.0F},
                                                 IkEffector{IkChain(right), IkGoal(glm::vec3(model[8][3])), 1.0F}};
    Pose pose = s.rest_pose();
    local_to_model(s, pose, model);
    // The larger of the two tips' errors, measured again by forward kinematics.
    const auto worst = [&](const Pose& solved) {
      local_to_model(s, solved, check);
      return std::max(glm::length(glm::vec3(check[5][3]) - effectors[0].goal.position),
                      glm::length(glm::vec3(check[8][3]) - effectors[1].goal.position));
    };
    const IkResult r = solve_sdls_buss2005(s, effectors, IkSettings{}, pose, model);
    ASSERT_NEAR(r.error, worst(pose), 1e-5F);
    both += r.reached ? 1 : 0;
    // FABRIK's tree form (sub-bases at the fork) on the same goals, truthful too.
    Pose fpose = s.rest_pose();
    local_to_model(s, fpose, model);
    const IkResult f = solve_fabrik_tree_aristidou2011(s, effectors, IkSettings{}, fpose, model);
    const float fworst = worst(fpose);
    ASSERT_NEAR(f.error, fworst, 1e-5F);
    ASSERT_EQ(f.reached, fworst <= 1e-3F);
    fabrik_both += f.reached ? 1 : 0;
  }
  std::printf("two effectors: both reached in %d of 200 (SDLS), %d (FABRIK with sub-bases)\n", both, fabrik_both);
  EXPECT_GT(both, 180);
  EXPECT_GT(fabrik_both, 170);
}

// A spine of three joints and a head, the eyes 0.1 m ahead of the head joint (+z), looking along +z.
TEST(IkAim, TheHeadLooksAtTheTargetWithTheTurnSpreadOverTheSpine) {
  const Skeleton s = straight_chain(4, 0.15F);
  const std::vector<int> joints = all_joints(s);
  const std::array<float, 4> weights = {0.2F, 0.3F, 0.5F, 1.0F};
  AimSettings settings;
  settings.offset = glm::vec3(0.0F, 0.05F, 0.1F);
  settings.weights = weights;
  Pcg32 rng(3);
  std::vector<glm::mat4> model(4);
  for (int i = 0; i < 500; ++i) {
    // Somewhere in front, 0.5 to 3 m away.
    const glm::vec3 target(uf(rng, -2, 2), uf(rng, -1, 2), uf(rng, 0.5F, 3));
    Pose pose = s.rest_pose();
    local_to_model(s, pose, model);
    const IkResult r = solve_aim(s, IkChain{joints}, target, settings, pose, model);
    ASSERT_TRUE(r.reached) << "target " << i << ": " << r.angular_error << " rad off";
    // Measured again: the eyes' forward axis points at the target.
    const glm::vec3 eyes(model[3] * glm::vec4(settings.offset, 1.0F));
    const glm::vec3 forward = model_rotation(model, 3) * settings.forward;
    ASSERT_GT(glm::dot(glm::normalize(target - eyes), forward), std::cos(1e-3F));
    // Up leans towards the pole (+y): never upside down.
    ASSERT_GT(glm::dot(model_rotation(model, 3) * settings.up, settings.pole), 0.0F);
    // The spine's first joint took about a fifth of the turn: more than nothing, well short of all of it.
    const float whole = angle_between(glm::quat(1, 0, 0, 0), rotation_between(glm::vec3(0, 0, 1), target - glm::vec3(0, 0.5F, 0.1F)));
    if (whole > 0.3F) {
      const float first = angle_between(glm::quat(1, 0, 0, 0), pose.rotation[0]);
      ASSERT_GT(first, 0.1F * whole) << "target " << i;
      ASSERT_LT(first, 0.35F * whole) << "target " << i;
    }
  }
}

TEST(IkAim, ALimitedNeckStopsShortAndSaysSo) {
  const Skeleton s = straight_chain(2, 0.15F);
  const std::vector<int> joints = all_joints(s);
  std::array<JointLimit, 2> limits{};
  limits[1].kind = JointLimit::Kind::Hinge;  // the head turns left and right only, 1 rad either way
  limits[1].axis = glm::vec3(0.0F, 1.0F, 0.0F);
  limits[1].min = -1.0F;
  limits[1].max = 1.0F;
  std::vector<glm::mat4> model(2);
  Pose pose = s.rest_pose();
  local_to_model(s, pose, model);
  const IkResult r = solve_aim(s, IkChain(joints, limits), glm::vec3(-3.0F, 0.15F, -1.0F), AimSettings{}, pose, model);
  EXPECT_FALSE(r.reached);
  EXPECT_NEAR(r.angular_error, std::atan2(3.0F, -1.0F) - 1.0F, 1e-4F);  // as far round as the limit lets it
  EXPECT_LE(limit_excess(limits[1], s.rest_pose().rotation[1], pose.rotation[1]), 1e-5F);
}

// A pelvis 0.9 m up and two legs (hip, knee bent a little, ankle) standing on y = 0.
Skeleton legs() {
  RawSkeleton raw;
  const auto add = [&](const char* name, int parent, glm::vec3 t, glm::quat q = glm::quat(1, 0, 0, 0)) {
    RawJoint j;
    j.name = name;
    j.parent = parent;
    j.rest.translation = t;
    j.rest.rotation = q;
    raw.joints.push_back(j);
  };
  add("pelvis", -1, glm::vec3(0, 0.9F, 0));
  add("hip_l", 0, glm::vec3(-0.1F, 0, 0), glm::angleAxis(-0.1F, glm::vec3(1, 0, 0)));
  add("knee_l", 1, glm::vec3(0, -0.45F, 0), glm::angleAxis(0.2F, glm::vec3(1, 0, 0)));
  add("ankle_l", 2, glm::vec3(0, -0.4F, 0), glm::angleAxis(-0.1F, glm::vec3(1, 0, 0)));
  add("hip_r", 0, glm::vec3(0.1F, 0, 0), glm::angleAxis(-0.1F, glm::vec3(1, 0, 0)));
  add("knee_r", 4, glm::vec3(0, -0.45F, 0), glm::angleAxis(0.2F, glm::vec3(1, 0, 0)));
  add("ankle_r", 5, glm::vec3(0, -0.4F, 0), glm::angleAxis(-0.1F, glm::vec3(1, 0, 0)));
  return Skeleton::build(raw).value();
}

TEST(IkRecipes, FeetStayOnASlopeAndOnAStep) {
  const Skeleton s = legs();
  const std::array<std::array<int, 3>, 2> leg_joints = {{{1, 2, 3}, {4, 5, 6}}};
  FootPlanting planting;
  planting.pelvis = 0;
  planting.legs = leg_joints;
  // A slope down to the left, 0.1 m per metre, 5 cm below y = 0 at x = 0.
  const GroundProbe slope = [](float x, float) { return GroundHit{0.1F * x - 0.05F, glm::normalize(glm::vec3(-0.1F, 1.0F, 0.0F))}; };
  std::vector<glm::mat4> before(7), model(7);
  Pose pose = s.rest_pose();
  local_to_model(s, pose, before);
  model = before;
  const IkResult r = plant_feet(s, planting, slope, pose, model);
  EXPECT_TRUE(r.reached) << r.error;
  for (int a : {3, 6}) {
    const glm::vec3 was(before[static_cast<std::size_t>(a)][3]), now(model[static_cast<std::size_t>(a)][3]);
    EXPECT_NEAR(now.y, was.y + 0.1F * was.x - 0.05F, 1e-4F) << "ankle " << a;  // its height above the ground kept
    EXPECT_NEAR(now.x, was.x, 1e-4F);
    EXPECT_NEAR(now.z, was.z, 1e-4F);
    // The foot keeps its animated orientation, tilted onto the slope.
    const glm::quat tilt = rotation_between(glm::vec3(0, 1, 0), glm::vec3(-0.1F, 1.0F, 0.0F));
    EXPECT_LT(angle_between(model_rotation(model, a), tilt * model_rotation(before, a)), 1e-4F);
  }
  // The pelvis went down by the lower foot's drop (0.06 m at x = -0.1).
  EXPECT_NEAR(model[0][3].y, 0.9F - 0.06F, 1e-5F);
  // A 10 cm step under the left foot only: the pelvis stays, the left knee bends up.
  const GroundProbe step = [](float x, float) { return GroundHit{x < 0.0F ? 0.1F : 0.0F, glm::vec3(0, 1, 0)}; };
  pose = s.rest_pose();
  model = before;
  EXPECT_TRUE(plant_feet(s, planting, step, pose, model).reached);
  EXPECT_NEAR(model[0][3].y, 0.9F, 1e-6F);
  EXPECT_NEAR(model[3][3].y, before[3][3].y + 0.1F, 1e-4F);
  EXPECT_NEAR(model[6][3].y, before[6][3].y, 1e-4F);
}

TEST(IkChainFile, ReadsTheShippedArmWithItsLimits) {
  auto file = read_ik_chain_file(KINEMA_SOURCE_DIR "/scenes/ik/arm.json");
  ASSERT_TRUE(file) << file.error().message;
  ASSERT_EQ(file->skeleton.joint_count(), 4U);
  EXPECT_EQ(file->skeleton.names()[1], "elbow");
  EXPECT_EQ(file->limits[0].kind, JointLimit::Kind::Ball);
  EXPECT_FLOAT_EQ(file->limits[0].swing.y, 1.2F);
  EXPECT_FLOAT_EQ(file->limits[0].twist_min, -0.8F);
  EXPECT_EQ(file->limits[1].kind, JointLimit::Kind::Hinge);
  EXPECT_FLOAT_EQ(file->limits[1].max, 2.6F);
  EXPECT_FLOAT_EQ(file->limits[2].stiffness, 0.2F);
  EXPECT_EQ(file->limits[3].kind, JointLimit::Kind::Free);
  EXPECT_TRUE(validate_chain(file->skeleton, file->chain()));
  // The shoulder sits where the file puts it.
  std::vector<glm::mat4> model(4);
  local_to_model(file->skeleton, file->skeleton.rest_pose(), model);
  EXPECT_FLOAT_EQ(model[3][3].y, 1.4F + 0.3F + 0.27F + 0.09F);
}

TEST(IkChainFile, NamesTheJsonPathOfWhatIsWrong) {
  const auto error = [](std::string_view text) { return ik_chain_from_json_text(text).error().message; };
  const std::string head = R"({"format": "kinema-ik-chain", "version": 1, "joints": [{"name": "a"}, )";
  EXPECT_EQ(error(head + R"({"name": "b", "limit": {"ball": {"twist": [0.5, -0.5]}}}]})"),
            "joints[1].limit.ball: twist_min: 0.500000 is above twist_max -0.500000");
  EXPECT_EQ(error(head + R"({"name": "b", "limit": {"hinge": {"min": 0}}}]})"), "joints[1].limit.hinge.axis: missing (the hinge's axis in the joint's frame)");
  EXPECT_EQ(error(head + R"({"name": "b", "limit": {"cone": {}}}]})"), "joints[1].limit: expected {\"hinge\": {...}} or {\"ball\": {...}}, found {\"cone\":{}}");
  EXPECT_EQ(error(head + R"({"name": "b", "stiffness": 1.5}]})"), "joints[1].stiffness: expected a number from 0.000000 to 1.000000, found 1.5");
  EXPECT_EQ(error(head + R"({"name": "a"}]})"), "joints[1] (a): the name \"a\" is also joints[0]'s");
  EXPECT_EQ(error(R"({"format": "kinema-ik-chain", "version": 1, "joints": [{"name": "a"}]})"), "joints: expected from 2 to 1024 joints, found 1");
  EXPECT_EQ(error(R"({"format": "kinema-clip", "version": 1})"), "format: expected \"kinema-ik-chain\", found \"kinema-clip\"");
  EXPECT_EQ(error("{\n\"format\": }"), "not valid JSON at line 2, column 11: syntax error while parsing value - unexpected '}'; expected '[', '{', or a literal");
  EXPECT_EQ(read_ik_chain_file("no-such-chain.json").error().message.rfind("no-such-chain.json", 0), 0U);
}

}  // namespace
}  // namespace kinema::skeleton
