// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/result.h"

#include <gtest/gtest.h>

#include "kinema/core/math.h"

namespace kinema {
namespace {

Result<int> parse_positive(int x) {
  if (x <= 0) return fail("expected a positive number, got " + std::to_string(x));
  return x;
}

TEST(Result, CarriesAValueOrAnActionableMessage) {
  EXPECT_EQ(*parse_positive(3), 3);
  const auto bad = parse_positive(-2);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "expected a positive number, got -2");
  EXPECT_EQ(bad.error().within("--points").message, "--points: expected a positive number, got -2");
}

TEST(Math, QuaternionsCrossBoundariesAsXyzw) {
  const Quat q = from_xyzw(0.1, 0.2, 0.3, 0.9);
  EXPECT_EQ(q.w, 0.9);
  const auto a = to_xyzw(q);
  EXPECT_EQ(a[0], 0.1);
  EXPECT_EQ(a[3], 0.9);
  EXPECT_EQ(kUp, Vec3(0.0, 1.0, 0.0));
}

}  // namespace
}  // namespace kinema
