// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Motion capture natively (issue 21's set): parsing CMU 01_01 (2752 frames of 96 channels, 31 joints
// and 7 End Sites) from text in memory, turning it into a skeleton and a clip, and both. The wasm side
// and three.js's BVHLoader on the same text are web/bench/mocap.bench.mjs.
#include <benchmark/benchmark.h>

#include "kinema/core/file.h"
#include "kinema/mocap/bvh.h"
#include "kinema/mocap/retarget.h"
#include "kinema/skeleton/clip_binding.h"
#include "kinema/skeleton/gltf_character.h"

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

// Retargeting one frame of CMU 01_01 onto RiggedFigure for 1000 characters (each its own source
// pose: frames spread over the capture), with and without the limb IK; time per character-frame.
void run_retarget(benchmark::State& state, bool limb_ik) {
  using namespace kinema;
  static const mocap::MotionCapture capture = mocap::to_motion_capture(mocap::parse_bvh(cmu_text(), "cmu").value()).value();
  static const skeleton::Character figure = skeleton::read_gltf_character(KINEMA_SHARED_DATA_DIR "/gltf/RiggedFigure/RiggedFigure.gltf").value();
  static const mocap::BoneMap target_map =
      mocap::read_bone_map_file(KINEMA_SOURCE_DIR "/scenes/mocap/riggedfigure.bone-map.json", figure.skeleton).value();
  mocap::RetargetOptions options;
  options.limb_ik = limb_ik;
  const auto r = mocap::Retargeter::build(capture.skeleton, mocap::preset_bone_map(capture.skeleton, mocap::BoneMapPreset::Cmu), figure.skeleton,
                                          target_map, options)
                     .value();
  std::vector<skeleton::Pose> sources(1000), targets(1000);
  skeleton::ClipSampler sampler(capture.skeleton, capture.clip);
  for (std::size_t k = 0; k < sources.size(); ++k) sampler.sample(0.02 * static_cast<double>(k), sources[k]);
  for (auto _ : state) {
    for (std::size_t k = 0; k < sources.size(); ++k) r.retarget(sources[k], targets[k]);
    benchmark::DoNotOptimize(targets.data());
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
void BM_Retarget_Cmu0101OnRiggedFigure_x1000(benchmark::State& state) { run_retarget(state, true); }
void BM_Retarget_Cmu0101OnRiggedFigure_RotationsOnly_x1000(benchmark::State& state) { run_retarget(state, false); }
BENCHMARK(BM_Retarget_Cmu0101OnRiggedFigure_x1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Retarget_Cmu0101OnRiggedFigure_RotationsOnly_x1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
