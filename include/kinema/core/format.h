// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Numbers in messages for people: "2.5", not std::to_string's "2.500000".
#include <cstdio>
#include <string>

namespace kinema {

/// x with up to 10 significant digits and no trailing zeros.
inline std::string to_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

}  // namespace kinema
