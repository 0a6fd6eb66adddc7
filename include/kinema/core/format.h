// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Numbers in messages for people: "2.5", not std::to_string's "2.500000".
#include <cstdio>
#include <cstdlib>
#include <string>

namespace kinema {

/// x with up to 10 significant digits and no trailing zeros.
inline std::string to_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

/// The shortest decimal that reads back as exactly x ("0.1", not "0.100000001"): for files that a
/// read and a write must leave unchanged.
inline std::string to_shortest_text(float x) {
  char buf[32];
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(x));
    if (std::strtof(buf, nullptr) == x) break;
  }
  return buf;
}

/// The same for a double (up to 17 digits).
inline std::string to_shortest_text(double x) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

}  // namespace kinema
