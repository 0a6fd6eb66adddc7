// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// The skeleton benchmark's fixtures, shared by the native benchmark (bench/skeleton_bench.cpp) and the
// wasm one (web/bindings/bench_bindings.cpp, timed by web/bench/skeleton.bench.mjs, which builds the
// same chain and mesh shapes for three.js): a 64-joint humanoid tree, a 100 000-vertex skin of 4
// influences over it, the FABRIK paper's 10-joint chain with 200 random reachable targets, and a leg
// with 200 targets for two-bone IK.
#include <array>
#include <span>
#include <vector>

#include "kinema/core/random.h"
#include "kinema/skeleton/ik.h"
#include "kinema/skeleton/ik_solvers.h"
#include "kinema/skeleton/pose.h"
#include "kinema/skeleton/skin.h"

namespace kinema::bench {

using namespace kinema::skeleton;

// A 64-joint tree: a spine of 8 with four limbs of 14 (the shape of a humanoid with fingers).
inline Skeleton humanoid64() {
  RawSkeleton raw;
  Pcg32 rng(64);
  const auto add = [&](int parent) {
    RawJoint j;
    j.name = "j";  // (not "j" + std::to_string(n): GCC 12's false -Wrestrict at -O3, its bug 105329)
    j.name += std::to_string(raw.joints.size());
    j.parent = parent;
    j.rest.translation = glm::vec3(rng.uniform(-0.1, 0.1), rng.uniform(0.05, 0.2), rng.uniform(-0.1, 0.1));
    j.rest.rotation = glm::normalize(glm::quat(1.0F, static_cast<float>(rng.uniform(-0.2, 0.2)), static_cast<float>(rng.uniform(-0.2, 0.2)),
                                               static_cast<float>(rng.uniform(-0.2, 0.2))));
    raw.joints.push_back(j);
    return static_cast<int>(raw.joints.size() - 1);
  };
  int spine = add(-1);
  for (int i = 1; i < 8; ++i) spine = add(spine);
  for (int limb = 0; limb < 4; ++limb) {
    int j = add(limb < 2 ? 7 : 0);
    for (int k = 1; k < 14; ++k) j = add(j);
  }
  return Skeleton::build(raw).value();
}

// 100 000 vertices with 4 influences each over the 64 joints.
inline const Skin& big_skin() {
  static const Skin skin = [] {
    RawSkin raw;
    Pcg32 rng(4);
    for (int j = 0; j < 64; ++j) {
      raw.joints.push_back(j);
      raw.inverse_bind.emplace_back(1.0F);
    }
    raw.influences = 4;
    for (int v = 0; v < 100000; ++v) {
      raw.positions.emplace_back(rng.uniform(-1, 1), rng.uniform(0, 2), rng.uniform(-1, 1));
      raw.normals.emplace_back(0.0F, 1.0F, 0.0F);
      const std::uint32_t base = rng.bounded(61);
      for (std::uint32_t k = 0; k < 4; ++k) {
        raw.vertex_joints.push_back(base + k);
        raw.vertex_weights.push_back(0.1F + rng.uniform_float());
      }
    }
    return Skin::build(raw, 64).value();
  }();
  return skin;
}

// The 10-joint chain (bones of 0.1 m, reach 0.9) from straight, towards 200 random reachable targets.
struct ChainCase {
  Skeleton skeleton;
  std::vector<int> chain;
  std::vector<glm::vec3> targets;
};

inline const ChainCase& chain10() {
  static const ChainCase c = [] {
    ChainCase k;
    RawSkeleton raw;
    for (int i = 0; i < 10; ++i) {
      RawJoint j;
      j.name = "j";  // (not "j" + std::to_string(i): GCC 12's false -Wrestrict, bug 105329)
      j.name += std::to_string(i);
      j.parent = i - 1;
      j.rest.translation = i == 0 ? glm::vec3(0.0F) : glm::vec3(0.0F, 0.1F, 0.0F);
      raw.joints.push_back(j);
      k.chain.push_back(i);
    }
    k.skeleton = Skeleton::build(raw).value();
    Pcg32 rng(200);
    while (k.targets.size() < 200) {
      const glm::vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      if (glm::length(p) < 0.9F) k.targets.push_back(p * 0.98F);
    }
    return k;
  }();
  return c;
}

using Solver = IkChainSolver;

/// The chain's IK settings: to 1e-3 of its length, up to 1000 sweeps.
inline IkSettings chain10_settings() {
  IkSettings settings;
  settings.tolerance = 1e-3F * 0.9F;
  settings.max_iterations = 1000;
  return settings;
}

/// Solve `i` of the chain benchmark: from straight towards target i % 200; the sweeps it took.
inline IkResult chain10_solve(Solver solve, std::size_t i, Pose& pose, std::vector<glm::mat4>& model) {
  const ChainCase& c = chain10();
  static const std::vector<glm::mat4> rest = [] {
    std::vector<glm::mat4> m(10);
    local_to_model(chain10().skeleton, chain10().skeleton.rest_pose(), m);
    return m;
  }();
  pose = c.skeleton.rest_pose();
  model = rest;
  return solve(c.skeleton, IkChain{c.chain}, c.targets[i % c.targets.size()], chain10_settings(), pose, model);
}

inline constexpr std::array<int, 3> kLeg = {0, 1, 2};

/// A leg (hip, knee bent a little, ankle; bones 0.45 and 0.4 m) and 200 targets within its reach.
struct LegCase {
  Skeleton skeleton;
  std::vector<glm::vec3> targets;
};

inline const LegCase& leg() {
  static const LegCase c = [] {
    LegCase k;
  RawSkeleton raw;
  raw.joints.resize(3);
  raw.joints[1].parent = 0;
  raw.joints[1].rest.translation = glm::vec3(0, -0.45F, 0);
  raw.joints[1].rest.rotation = glm::angleAxis(0.2F, glm::vec3(1, 0, 0));
  raw.joints[2].parent = 1;
  raw.joints[2].rest.translation = glm::vec3(0, -0.4F, 0);
    k.skeleton = Skeleton::build(raw).value();
  Pcg32 rng(2);
  while (k.targets.size() < 200) {
    const glm::vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (glm::length(p) < 0.8F && glm::length(p) > 0.1F) k.targets.push_back(p);
  }
    return k;
  }();
  return c;
}

}  // namespace kinema::bench
