// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Skeletons natively (the benchmark set): local-to-model for 1000 skeletons of 64 joints;
// linear blend and dual quaternion skinning of 4 influences in vertices per second on 1 and 2
// threads; IK in time per solve for a 10-joint chain to 1e-3 of its length over 200 random
// reachable targets (CCD, FABRIK; mean sweeps as a counter) and two-bone per solve.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "kinema/core/random.h"
#include "kinema/skeleton/ik_ccd_wang1991.h"
#include "kinema/skeleton/ik_dls_wampler1986.h"
#include "kinema/skeleton/ik_fabrik_aristidou2011.h"
#include "kinema/skeleton/ik_jacobian_transpose_wolovich1984.h"
#include "kinema/skeleton/ik_sdls_buss2005.h"
#include "kinema/skeleton/ik_two_bone.h"
#include "kinema/skeleton/pose.h"
#include "kinema/skeleton/skin.h"

using namespace kinema;
using namespace kinema::skeleton;

namespace {

// A 64-joint tree: a spine of 8 with four limbs of 14 (the shape of a humanoid with fingers).
Skeleton humanoid64() {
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

void BM_LocalToModel_1000x64(benchmark::State& state) {
  const Skeleton s = humanoid64();
  std::vector<Pose> poses(1000, s.rest_pose());
  std::vector<glm::mat4> model(1000 * s.joint_count());
  for (auto _ : state) {
    for (std::size_t k = 0; k < poses.size(); ++k) local_to_model(s, poses[k], std::span<glm::mat4>(model).subspan(k * s.joint_count(), s.joint_count()));
    benchmark::DoNotOptimize(model.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 1000 * static_cast<std::int64_t>(s.joint_count()));  // joints: 1e9 / rate = ns per joint
}
BENCHMARK(BM_LocalToModel_1000x64)->Unit(benchmark::kMicrosecond);

// 100 000 vertices with 4 influences each over the 64 joints.
const Skin& big_skin() {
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

void run_skinning(benchmark::State& state, SkinningMethod method, bool normals) {
  const Skeleton s = humanoid64();
  Pose pose = s.rest_pose();
  for (auto& q : pose.rotation) q = glm::normalize(q * glm::angleAxis(0.3F, glm::vec3(0, 0, 1)));
  std::vector<glm::mat4> model(s.joint_count()), matrices(64);
  local_to_model(s, pose, model);
  const Skin& skin = big_skin();
  skinning_matrices(skin, model, matrices);
  std::vector<float> pos(3 * skin.vertex_count()), nrm(normals ? 3 * skin.vertex_count() : 0);
  TaskSystem tasks(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    skin_vertices(skin, method, matrices, pos, nrm, &tasks);
    benchmark::DoNotOptimize(pos.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(skin.vertex_count()));
}

void BM_SkinLinearBlend4_Positions(benchmark::State& state) { run_skinning(state, SkinningMethod::LinearBlend, false); }
void BM_SkinLinearBlend4_PositionsNormals(benchmark::State& state) { run_skinning(state, SkinningMethod::LinearBlend, true); }
void BM_SkinDualQuaternion4_Positions(benchmark::State& state) { run_skinning(state, SkinningMethod::DualQuaternionKavan2007, false); }
void BM_SkinDualQuaternion4_PositionsNormals(benchmark::State& state) {
  run_skinning(state, SkinningMethod::DualQuaternionKavan2007, true);
}
BENCHMARK(BM_SkinLinearBlend4_Positions)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_SkinLinearBlend4_PositionsNormals)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_SkinDualQuaternion4_Positions)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_SkinDualQuaternion4_PositionsNormals)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The 10-joint chain (bones of 0.1 m, reach 0.9) from straight, towards 200 random reachable targets.
struct ChainCase {
  Skeleton skeleton;
  std::vector<int> chain;
  std::vector<glm::vec3> targets;
};

const ChainCase& chain10() {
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

using Solver = IkResult (*)(const Skeleton&, const IkChain&, const IkGoal&, const IkSettings&, Pose&, std::span<glm::mat4>);

void run_chain(benchmark::State& state, Solver solve) {
  const ChainCase& c = chain10();
  IkSettings settings;
  settings.tolerance = 1e-3F * 0.9F;  // 1e-3 of the chain's length
  settings.max_iterations = 1000;
  std::vector<glm::mat4> rest_model(10), model(10);
  local_to_model(c.skeleton, c.skeleton.rest_pose(), rest_model);
  Pose pose;
  std::size_t i = 0;
  std::int64_t sweeps = 0, reached = 0;
  for (auto _ : state) {
    pose = c.skeleton.rest_pose();
    model = rest_model;
    const IkResult r = solve(c.skeleton, IkChain{c.chain}, c.targets[i++ % c.targets.size()], settings, pose, model);
    sweeps += r.iterations;
    reached += r.reached ? 1 : 0;
    benchmark::DoNotOptimize(pose.rotation.data());
  }
  state.counters["mean_iterations"] = static_cast<double>(sweeps) / static_cast<double>(state.iterations());
  state.counters["reached"] = static_cast<double>(reached) / static_cast<double>(state.iterations());
}

void BM_IkCcdWang1991_Chain10(benchmark::State& state) { run_chain(state, &solve_ccd_wang1991); }
void BM_IkFabrikAristidou2011_Chain10(benchmark::State& state) { run_chain(state, &solve_fabrik_aristidou2011); }
void BM_IkJacobianTransposeWolovich1984_Chain10(benchmark::State& state) { run_chain(state, &solve_jacobian_transpose_wolovich1984); }
void BM_IkDlsWampler1986_Chain10(benchmark::State& state) { run_chain(state, &solve_dls_wampler1986); }
void BM_IkSdlsBuss2005_Chain10(benchmark::State& state) { run_chain(state, &solve_sdls_buss2005); }
BENCHMARK(BM_IkCcdWang1991_Chain10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkFabrikAristidou2011_Chain10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkJacobianTransposeWolovich1984_Chain10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkDlsWampler1986_Chain10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkSdlsBuss2005_Chain10)->Unit(benchmark::kMicrosecond);

constexpr std::array<int, 3> kLeg = {0, 1, 2};

void BM_IkTwoBone(benchmark::State& state) {
  RawSkeleton raw;
  raw.joints.resize(3);
  raw.joints[1].parent = 0;
  raw.joints[1].rest.translation = glm::vec3(0, -0.45F, 0);
  raw.joints[1].rest.rotation = glm::angleAxis(0.2F, glm::vec3(1, 0, 0));
  raw.joints[2].parent = 1;
  raw.joints[2].rest.translation = glm::vec3(0, -0.4F, 0);
  const Skeleton s = Skeleton::build(raw).value();
  std::vector<glm::vec3> targets;
  Pcg32 rng(2);
  while (targets.size() < 200) {
    const glm::vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (glm::length(p) < 0.8F && glm::length(p) > 0.1F) targets.push_back(p);
  }
  std::vector<glm::mat4> rest_model(3), model(3);
  local_to_model(s, s.rest_pose(), rest_model);
  Pose pose;
  std::size_t i = 0;
  for (auto _ : state) {
    pose = s.rest_pose();
    model = rest_model;
    const IkResult r = solve_two_bone(s, IkChain{kLeg}, targets[i++ % targets.size()], TwoBoneSettings{}, pose, model);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_IkTwoBone)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
