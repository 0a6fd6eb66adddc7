// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Key-frame sampling, natively: a clip of 1000 tracks of 100 keys (bench/anim_fixtures.h) sampled
// whole, for forward playback at 60 fps (cursors) and for random seeks. Items are tracks sampled;
// time per clip update = 1000 / rate.
#include <benchmark/benchmark.h>

#include "anim_fixtures.h"

using namespace kinema;

namespace {

void run_forward(benchmark::State& state, const anim::Clip& clip, double dt = 1.0 / 60.0) {
  anim::ClipCursor cursor = clip.make_cursor();
  std::vector<float> out(clip.value_count());
  double t = 0.0;
  for (auto _ : state) {
    clip.sample(t, cursor, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    t += dt;
    if (t > bench::kClipEnd) t -= bench::kClipEnd;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(clip.track_count()));
}

void run_seek(benchmark::State& state, const anim::Clip& clip) {
  const auto times = bench::random_times(4096);
  std::vector<float> out(clip.value_count());
  std::size_t i = 0;
  for (auto _ : state) {
    clip.sample(times[i++ & 4095], out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(clip.track_count()));
}

const anim::Clip& linear() {
  static const anim::Clip c = bench::benchmark_clip(anim::Interpolation::Linear);
  return c;
}
const anim::Clip& cubic() {
  static const anim::Clip c = bench::benchmark_clip(anim::Interpolation::CatmullRom);
  return c;
}
const anim::Clip& slerp() {
  static const anim::Clip c = bench::benchmark_clip(anim::Interpolation::Linear, anim::ValueType::Rotation);
  return c;
}

void ClipForwardLinear(benchmark::State& s) { run_forward(s, linear()); }
void ClipForwardCubic(benchmark::State& s) { run_forward(s, cubic()); }
void ClipForwardSlerp(benchmark::State& s) { run_forward(s, slerp()); }
// Where forward playback spends its time: no track enters a new segment (1 us steps), or every
// track does on every update (0.1 s steps, the key spacing).
void ClipForwardLinearWithinSegments(benchmark::State& s) { run_forward(s, linear(), 1e-6); }
void ClipForwardLinearEveryKey(benchmark::State& s) { run_forward(s, linear(), 0.1); }
void ClipSeekLinear(benchmark::State& s) { run_seek(s, linear()); }
void ClipSeekCubic(benchmark::State& s) { run_seek(s, cubic()); }
BENCHMARK(ClipForwardLinear);
BENCHMARK(ClipForwardCubic);
BENCHMARK(ClipForwardSlerp);
BENCHMARK(ClipForwardLinearWithinSegments);
BENCHMARK(ClipForwardLinearEveryKey);
BENCHMARK(ClipSeekLinear);
BENCHMARK(ClipSeekCubic);

}  // namespace

BENCHMARK_MAIN();
