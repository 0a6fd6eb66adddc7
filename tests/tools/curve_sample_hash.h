// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
#include <cstdint>

namespace kinema::testing {

/// A 64-bit FNV-1a hash of the bits of many samples of every curve type (values, derivatives,
/// lengths, arc-length parameters). Builds that compute the same numbers bit for bit give the same
/// hash: the native tests, the wasm tests and the studio's module all call this one function.
std::uint64_t curve_sample_hash();

}  // namespace kinema::testing
