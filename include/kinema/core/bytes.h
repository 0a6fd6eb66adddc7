// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// Binary file writers' byte order: a 4-byte value appended to a buffer little-endian (binary PLY as
// Kinema writes it) or big-endian (legacy VTK, by that format's definition), on any host.
#include <algorithm>
#include <bit>
#include <cstring>
#include <string>
#include <type_traits>

namespace kinema {

template <std::endian Order, class T>
void append_bytes(std::string& out, T value) {
  static_assert(sizeof(T) == 4 && std::is_trivially_copyable_v<T>, "4-byte values only");
  char b[4];
  std::memcpy(b, &value, 4);
  if constexpr (std::endian::native != Order) std::reverse(b, b + 4);
  out.append(b, 4);
}

template <class T>
void append_le(std::string& out, T value) {
  append_bytes<std::endian::little>(out, value);
}

template <class T>
void append_be(std::string& out, T value) {
  append_bytes<std::endian::big>(out, value);
}

}  // namespace kinema
