// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
#include <gtest/gtest.h>

#include "kinema/particles/system.h"

namespace kinema::particles {

/// The system for a description the test expects to be valid (a failure names the field).
inline ParticleSystem make_system(SystemDesc d) {
  auto s = ParticleSystem::create(std::move(d));
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? std::move(*s) : ParticleSystem{};
}

}  // namespace kinema::particles
