// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Skeletons natively (the benchmark set): local-to-model for 1000 skeletons of 64 joints;
// linear blend and dual quaternion skinning of 4 influences in vertices per second on 1 and 2
// threads; IK in time per solve for a 10-joint chain to 1e-3 of its length over 200 random
// reachable targets (every solver; mean sweeps as a counter), the same solvers tracking a moving
// target from their last pose (as in a game), and two-bone per solve. The fixtures are
// in skeleton_fixtures.h, which the wasm benchmark shares.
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
#include "skeleton_fixtures.h"

using namespace kinema;
using namespace kinema::skeleton;
using namespace kinema::bench;

namespace {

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

void run_chain(benchmark::State& state, Solver solve) {
  std::vector<glm::mat4> model(10);
  Pose pose;
  std::size_t i = 0;
  std::int64_t sweeps = 0, reached = 0;
  for (auto _ : state) {
    const IkResult r = chain10_solve(solve, i++, pose, model);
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

// How IK runs in a game or the studio: the target moves a little each frame (a circle of radius 0.6
// m at 60 steps a turn, tilted) and each solve starts from the last one's pose.
void run_tracking(benchmark::State& state, Solver solve) {
  const ChainCase& c = chain10();
  std::vector<glm::mat4> model(10);
  Pose pose = c.skeleton.rest_pose();
  local_to_model(c.skeleton, pose, model);
  std::size_t i = 0;
  std::int64_t sweeps = 0, reached = 0;
  for (auto _ : state) {
    const float a = 6.2831853F * static_cast<float>(i++ % 60) / 60.0F;
    const glm::vec3 target(0.6F * std::cos(a), 0.3F + 0.2F * std::sin(a), 0.6F * std::sin(a));
    const IkResult r = solve(c.skeleton, IkChain{c.chain}, target, chain10_settings(), pose, model);
    sweeps += r.iterations;
    reached += r.reached ? 1 : 0;
    benchmark::DoNotOptimize(pose.rotation.data());
  }
  state.counters["mean_iterations"] = static_cast<double>(sweeps) / static_cast<double>(state.iterations());
  state.counters["reached"] = static_cast<double>(reached) / static_cast<double>(state.iterations());
}
void BM_IkCcdWang1991_Chain10_Tracking(benchmark::State& state) { run_tracking(state, &solve_ccd_wang1991); }
void BM_IkFabrikAristidou2011_Chain10_Tracking(benchmark::State& state) { run_tracking(state, &solve_fabrik_aristidou2011); }
void BM_IkDlsWampler1986_Chain10_Tracking(benchmark::State& state) { run_tracking(state, &solve_dls_wampler1986); }
void BM_IkSdlsBuss2005_Chain10_Tracking(benchmark::State& state) { run_tracking(state, &solve_sdls_buss2005); }
BENCHMARK(BM_IkCcdWang1991_Chain10_Tracking)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkFabrikAristidou2011_Chain10_Tracking)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkDlsWampler1986_Chain10_Tracking)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkSdlsBuss2005_Chain10_Tracking)->Unit(benchmark::kMicrosecond);

void BM_IkTwoBone(benchmark::State& state) {
  const Skeleton& s = leg().skeleton;
  const std::vector<glm::vec3>& targets = leg().targets;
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
