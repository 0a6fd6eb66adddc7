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

}  // namespace

BENCHMARK_MAIN();
