// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Helpers for the anim tests: building tracks from short key lists.
#include <gtest/gtest.h>

#include <array>
#include <initializer_list>
#include <vector>

#include "kinema/anim/track.h"

namespace kinema::anim::testing {

inline RawKey key(double t, std::vector<double> v, Interpolation i = Interpolation::Linear) {
  RawKey k;
  k.time = t;
  k.value = std::move(v);
  k.interpolation = i;
  return k;
}

inline Track build(RawTrack raw) {
  auto t = Track::build(raw);
  EXPECT_TRUE(t.has_value()) << (t ? "" : t.error().message);
  return t ? std::move(*t) : Track{};
}

inline std::vector<float> at(const Track& track, double t) {
  std::vector<float> out(static_cast<std::size_t>(track.components()));
  track.sample(t, out);
  return out;
}

inline float at1(const Track& track, double t) { return at(track, t)[0]; }

}  // namespace kinema::anim::testing
