// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/assert.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace kinema {
namespace {

struct AssertFired : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void throwing_hook(const char* expression, const char* message, const char*, int) {
  throw AssertFired(std::string(expression) + ": " + message);
}

TEST(Assert, CallsTheInstalledHookWithTheExpressionAndMessage) {
  const AssertHook previous = set_assert_hook(&throwing_hook);
  try {
    assert_failed("x > 0", "x must be positive", __FILE__, __LINE__);
    FAIL() << "the hook did not run";
  } catch (const AssertFired& e) {
    EXPECT_STREQ(e.what(), "x > 0: x must be positive");
  }
  EXPECT_EQ(set_assert_hook(previous), &throwing_hook);
}

TEST(Assert, MacroFiresOnlyWhenAssertsAreEnabled) {
  const AssertHook previous = set_assert_hook(&throwing_hook);
  int evaluated = 0;
  auto check = [&] {
    KINEMA_ASSERT((++evaluated, false), "always false");
  };
#if defined(KINEMA_ENABLE_ASSERTS)
  EXPECT_THROW(check(), AssertFired);
  EXPECT_EQ(evaluated, 1);
#else
  EXPECT_NO_THROW(check());
  EXPECT_EQ(evaluated, 0);  // compiled out: the condition is not even evaluated
#endif
  set_assert_hook(previous);
}

}  // namespace
}  // namespace kinema
