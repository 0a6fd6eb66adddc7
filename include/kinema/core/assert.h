// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// KINEMA_ASSERT checks a programmer's promise (an index in range, a span of the right size). It is on
// in Debug and RelWithDebInfo builds (KINEMA_ENABLE_ASSERTS) and compiles to nothing in Release.
// A failed assert calls the installed hook; the default hook prints the message and aborts. Tests
// install a hook that throws so that they can check that an assert fires.

namespace kinema {

/// Called with the failed expression, a message, and the source location.
using AssertHook = void (*)(const char* expression, const char* message, const char* file, int line);

/// Installs `hook` (nullptr restores the default) and returns the previous one.
AssertHook set_assert_hook(AssertHook hook) noexcept;

/// Reports a failed assert through the current hook. Called by KINEMA_ASSERT.
void assert_failed(const char* expression, const char* message, const char* file, int line);

}  // namespace kinema

#if defined(KINEMA_ENABLE_ASSERTS)
#define KINEMA_ASSERT(condition, message)                                     \
  do {                                                                        \
    if (!(condition)) ::kinema::assert_failed(#condition, message, __FILE__, __LINE__); \
  } while (false)
#else
#define KINEMA_ASSERT(condition, message) \
  do {                                    \
    (void)sizeof(condition);              \
  } while (false)
#endif
