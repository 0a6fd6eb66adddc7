// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/random.h"

#include <gtest/gtest.h>

#include <string>

namespace kinema {
namespace {

// The reference implementation's demo (pcg32-demo in pcg-c-basic, pcg-random.org) seeds with
// initstate 42 and initseq 54 and prints these first numbers, coin flips and dice rolls.
TEST(Pcg32, ReproducesTheReferenceDemoSequence) {
  Pcg32 rng(42u, 54u);
  const std::uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (std::uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
  std::string coins;
  for (int i = 0; i < 65; ++i) coins += rng.bounded(2) ? 'H' : 'T';
  EXPECT_EQ(coins, "HHTTTHTHHHTHTTTHHHHHTTTHHHTHTHTHTTHTTTHHHHHHTTTTHHTTTTTHTTTTTTTHT");
  std::string rolls;
  for (int i = 0; i < 33; ++i) rolls += std::to_string(rng.bounded(6) + 1) + (i < 32 ? " " : "");
  EXPECT_EQ(rolls, "3 4 1 1 2 2 3 2 4 3 2 4 3 3 5 2 3 1 3 1 5 1 4 1 5 6 4 6 6 2 6 3 3");
}

TEST(Pcg32, AdvanceSkipsExactlyThatManyDraws) {
  Pcg32 a(7u, 3u), b(7u, 3u);
  for (int i = 0; i < 1000; ++i) a.next_u32();
  b.advance(1000);
  EXPECT_EQ(a.next_u32(), b.next_u32());
}

TEST(Pcg32, UniformStaysInTheHalfOpenUnitInterval) {
  Pcg32 rng(1u, 1u);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = rng.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
  }
  EXPECT_NEAR(sum / 100000.0, 0.5, 0.005);
}

TEST(Pcg32, StreamsDiffer) {
  Pcg32 a(5u, 1u), b(5u, 2u);
  int same = 0;
  for (int i = 0; i < 64; ++i) same += a.next_u32() == b.next_u32();
  EXPECT_LT(same, 2);
}

}  // namespace
}  // namespace kinema
