// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// A fixed amount of clip sampling, for instruction counts (valgrind --tool=callgrind), which do not
// move with the load of a shared machine as timings do:
//   kinema_anim_probe KIND DT UPDATES    (KIND 0 vec3 linear, 1 vec3 cubic, 2 quaternion slerp)
// Instructions per update = (count at UPDATES + 1 - count at 1) / UPDATES; see docs/benchmarks.md.
#include <cstdio>
#include <cstdlib>

#include "anim_fixtures.h"

using namespace kinema;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: kinema_anim_probe KIND DT UPDATES\n");
    return 2;
  }
  const int kind = std::atoi(argv[1]);
  const double dt = std::atof(argv[2]);
  const int updates = std::atoi(argv[3]);
  const anim::Clip clip = kind == 1   ? bench::benchmark_clip(anim::Interpolation::CatmullRom)
                          : kind == 2 ? bench::benchmark_clip(anim::Interpolation::Linear, anim::ValueType::Rotation)
                                      : bench::benchmark_clip(anim::Interpolation::Linear);
  anim::ClipCursor cursor = clip.make_cursor();
  std::vector<float> out(clip.value_count());
  double t = 0.05;
  for (int i = 0; i < updates; ++i) {
    clip.sample(t, cursor, out);
    t += dt;
    if (t > bench::kClipEnd - 0.1) t = 0.05;
  }
  std::printf("%g\n", static_cast<double>(out[5]));
  return 0;
}
