// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// Prints curve_sample_hash(): the native and the wasm build run this same program, and the hashes
// must be equal (bit-identical results, -ffp-contract=off).
#include <cinttypes>
#include <cstdio>

#include "curve_sample_hash.h"

int main() {
  std::printf("%016" PRIx64 "\n", kinema::testing::curve_sample_hash());
  return 0;
}
