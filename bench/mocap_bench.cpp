// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Motion capture natively (issue 21's set): parsing CMU 01_01 (2752 frames of 96 channels, 31 joints
// and 7 End Sites) from text in memory, turning it into a skeleton and a clip, and both. The wasm side
// and three.js's BVHLoader on the same text are web/bench/mocap.bench.mjs.
#include <benchmark/benchmark.h>

#include "kinema/core/file.h"
#include "kinema/mocap/bvh.h"

namespace {

const std::string& cmu_text() {
  static const std::string text = kinema::read_whole_file(KINEMA_SHARED_DATA_DIR "/bvh/cmu_01_01.bvh").value();
  return text;
}

void BM_BvhParse_Cmu0101(benchmark::State& state) {
  const std::string& text = cmu_text();
  for (auto _ : state) {
    auto bvh = kinema::mocap::parse_bvh(text, "cmu_01_01.bvh");
    benchmark::DoNotOptimize(bvh->motion.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_BvhParse_Cmu0101)->Unit(benchmark::kMillisecond);

void BM_BvhToMotionCapture_Cmu0101(benchmark::State& state) {
  const auto bvh = kinema::mocap::parse_bvh(cmu_text(), "cmu_01_01.bvh").value();
  for (auto _ : state) {
    auto m = kinema::mocap::to_motion_capture(bvh);
    benchmark::DoNotOptimize(m->clip.value_count());
  }
}
BENCHMARK(BM_BvhToMotionCapture_Cmu0101)->Unit(benchmark::kMillisecond);

// What three.js's BVHLoader.parse does: text to a skeleton and a clip.
void BM_BvhParseAndImport_Cmu0101(benchmark::State& state) {
  const std::string& text = cmu_text();
  for (auto _ : state) {
    auto bvh = kinema::mocap::parse_bvh(text, "cmu_01_01.bvh");
    auto m = kinema::mocap::to_motion_capture(*bvh);
    benchmark::DoNotOptimize(m->clip.value_count());
  }
}
BENCHMARK(BM_BvhParseAndImport_Cmu0101)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
