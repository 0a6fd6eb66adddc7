// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Blend shapes natively (issue 22's set): the ICT face (24 591 vertices) with all 53 expression
// shapes at non-zero weights, evaluated into positions on one thread and on two, with the normals
// recomputed from the triangles, and a typical frame (a third of the shapes at zero). The wasm side and
// three.js's CPU morph path on the same face are web/bench/morph.bench.mjs.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "kinema/anim/gltf.h"
#include "kinema/core/task.h"
#include "kinema/morph/blend_shapes.h"
#include "kinema/morph/solve.h"

namespace {

using kinema::morph::BlendShapeSet;

const BlendShapeSet& face() {
  static const BlendShapeSet s = [] {
    const auto file = kinema::anim::read_gltf(KINEMA_SHARED_DATA_DIR "/face/ICTFace.glb").value();
    return BlendShapeSet::build(kinema::morph::blend_shapes_from_gltf(file.morph_primitives.at(0), "ICTFace.glb").value()).value();
  }();
  return s;
}

std::vector<float> weights(float zero_share) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  std::vector<float> w(face().shape_count());
  for (float& x : w) x = u(rng) < zero_share ? 0.0F : 0.05F + 0.9F * u(rng);
  return w;
}

void run(benchmark::State& state, float zero_share, bool normals) {
  const BlendShapeSet& f = face();
  const std::vector<float> w = weights(zero_share);
  std::vector<float> p(3 * f.vertex_count()), n(normals ? 3 * f.vertex_count() : 0);
  kinema::TaskSystem tasks(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    f.evaluate(w, p, n, &tasks);
    benchmark::DoNotOptimize(p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(f.vertex_count()));
}

void BM_BlendShapes_IctAll53(benchmark::State& state) { run(state, 0.0F, false); }
BENCHMARK(BM_BlendShapes_IctAll53)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_BlendShapes_IctAll53_WithNormals(benchmark::State& state) { run(state, 0.0F, true); }
BENCHMARK(BM_BlendShapes_IctAll53_WithNormals)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_BlendShapes_IctTypicalFrame(benchmark::State& state) { run(state, 0.35F, false); }
BENCHMARK(BM_BlendShapes_IctTypicalFrame)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

// One frame of the ICT face's 68 landmarks solved into its 53 weights (the head turned, every shape
// at a non-zero weight), from the previous frame's weights, as a take is solved.
void BM_FaceSolve_Ict68Markers(benchmark::State& state) {
  const BlendShapeSet& f = face();
  // ICTFace.json's landmark vertices (the usual 68-point layout).
  static const std::vector<std::uint32_t> vertices = {
      1225, 1888, 1052, 367,  1719, 1722, 2199, 1447, 966,  3661, 4390, 3927, 3924, 2608, 3272, 4088, 3443, 268,  493,  1914, 2044, 1401, 3615,
      4240, 4114, 2734, 2509, 978,  4527, 4942, 4857, 1140, 2075, 1147, 4269, 3360, 1507, 1542, 1537, 1528, 1518, 1511, 3742, 3751, 3756, 3721,
      3725, 3732, 5708, 5695, 2081, 0,    4275, 6200, 6213, 6346, 6461, 5518, 5957, 5841, 5702, 5711, 5533, 6216, 6207, 6470, 5517, 5966};
  const kinema::morph::Landmarks marks = kinema::morph::ict_landmarks(vertices);
  kinema::morph::SolveSettings settings;
  settings.stable = kinema::morph::ict_stable_landmarks();
  settings.exclusive = kinema::morph::ict_exclusive_pairs(f);
  settings.smoothness = 1e-5F;
  const auto solver = kinema::morph::FaceSolver::build(f, marks, settings).value();
  std::vector<float> w = weights(0.0F);
  for (const auto& [a, b] : settings.exclusive) w[static_cast<std::size_t>(b)] = 0.0F;
  const glm::quat head = glm::angleAxis(0.1F, glm::vec3(0.0F, 1.0F, 0.0F));
  std::vector<glm::vec3> markers;
  for (const glm::vec3& p : kinema::morph::landmark_positions(f, marks, w)) markers.push_back(head * p + glm::vec3(0.01F, 0.0F, 0.0F));
  const std::vector<std::uint8_t> present(markers.size(), 1);
  std::vector<float> previous = w;
  for (float& x : previous) x = std::max(0.0F, x - 0.03F);  // the last frame, a little off
  int sweeps = 0;
  for (auto _ : state) {
    auto r = solver.solve_frame(markers, present, previous);
    sweeps = r->sweeps;
    benchmark::DoNotOptimize(r->weights.data());
  }
  state.counters["sweeps"] = sweeps;
}
BENCHMARK(BM_FaceSolve_Ict68Markers)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
