// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// three.js's PropertyBinding.sanitizeNodeName: the names its bones get ("Bone.001" -> "Bone001"),
// for comparing Kinema's joints (the file's names) with three.js references.
#include <string>

namespace kinema::test {

inline std::string three_name(const std::string& name) {
  std::string out;
  for (char ch : name) {
    if (ch == '[' || ch == ']' || ch == '.' || ch == ':' || ch == '/') continue;
    out += ch == ' ' || ch == '\t' || ch == '\n' ? '_' : ch;
  }
  return out;
}

}  // namespace kinema::test
