// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Result<T>: the value of an operation on data that may be wrong (a file, a parameter, user input),
// or an Error whose message a person can act on: where (file, line, JSON path, argument), what was
// expected and what was found. Programmer errors use KINEMA_ASSERT instead (see assert.h).
#include <string>
#include <utility>

#include <tl/expected.hpp>

namespace kinema {

/// Why an operation on data failed.
struct Error {
  std::string message;  ///< Human-readable: names the place, the expectation and what was found.

  /// The same error with `where` put in front ("points[3]: ..."), for errors passed up a level.
  [[nodiscard]] Error within(const std::string& where) const { return Error{where + ": " + message}; }
};

template <class T>
using Result = tl::expected<T, Error>;

/// Status of an operation that returns no value.
using Status = Result<void>;

/// The failed Result for a message: `return fail("knots must not decrease");`
inline tl::unexpected<Error> fail(std::string message) { return tl::unexpected<Error>(Error{std::move(message)}); }

}  // namespace kinema
