// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/assert.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace kinema {
namespace {

void default_hook(const char* expression, const char* message, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: KINEMA_ASSERT(%s) failed: %s\n", file, line, expression, message);
  std::abort();
}

std::atomic<AssertHook> g_hook{&default_hook};

}  // namespace

AssertHook set_assert_hook(AssertHook hook) noexcept {
  return g_hook.exchange(hook != nullptr ? hook : &default_hook);
}

void assert_failed(const char* expression, const char* message, const char* file, int line) {
  g_hook.load()(expression, message, file, line);
}

}  // namespace kinema
