// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/particles/store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kinema/core/random.h"

namespace kinema::particles {
namespace {

TEST(ParticleStore, SpawnsUpToItsCapacityWithDefaults) {
  ParticleStore s = ParticleStore::create(10).value();
  auto [first, count] = s.spawn(4);
  EXPECT_EQ(first, 0u);
  EXPECT_EQ(count, 4u);
  EXPECT_EQ(s.column(Column::Mass)[3], 1.0F);
  EXPECT_TRUE(std::isinf(s.column(Column::Lifetime)[0]));
  EXPECT_EQ(s.column(Column::ColorA)[0], 1.0F);
  auto [first2, count2] = s.spawn(100);
  EXPECT_EQ(first2, 4u);
  EXPECT_EQ(count2, 6u);  // full
  EXPECT_EQ(s.size(), 10u);
}

TEST(ParticleStore, KillingMovesTheLastParticleAndEveryColumnWithIt) {
  ParticleStore s = ParticleStore::create(8).value();
  const std::size_t heat = s.add_column("heat").value();
  s.spawn(5);
  for (std::size_t i = 0; i < 5; ++i) {
    s.column(Column::PositionX)[i] = static_cast<float>(i);
    s.column(heat)[i] = 10.0F * static_cast<float>(i);
    s.column(Column::Lifetime)[i] = i % 2 == 0 ? 0.5F : 10.0F;  // 0, 2 and 4 expire
    s.column(Column::Age)[i] = 1.0F;
  }
  EXPECT_EQ(s.kill_expired(), 3u);
  ASSERT_EQ(s.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    // Whatever moved, its user column moved with it.
    EXPECT_EQ(s.column(heat)[i], 10.0F * s.column(Column::PositionX)[i]);
    EXPECT_EQ(std::fmod(s.column(Column::PositionX)[i], 2.0F), 1.0F);
  }
  EXPECT_FALSE(s.add_column("late"));  // only before the first particle
  EXPECT_EQ(s.find_column("heat"), static_cast<int>(heat));
  EXPECT_EQ(s.find_column("velocity_y"), static_cast<int>(Column::VelocityY));
}

TEST(ParticleStore, RefusesAnAbsurdCapacity) {
  EXPECT_FALSE(ParticleStore::create(0));
  auto huge = ParticleStore::create((std::size_t{1} << 28) + 1);  // (size_t is 32 bits in wasm)
  ASSERT_FALSE(huge);
  EXPECT_NE(huge.error().message.find("capacity"), std::string::npos);
}

}  // namespace
}  // namespace kinema::particles

namespace kinema::particles {
namespace {

// kill_all plans the moves once and applies them column by column: the same store as kill() from
// the highest index down, for random sets of indices (neighbours, the last ones, all of them).
TEST(ParticleStore, KillAllMatchesKillingOneByOneFromTheTop) {
  Pcg32 rng(5);
  for (int round = 0; round < 50; ++round) {
    ParticleStore a = ParticleStore::create(300).value(), b = ParticleStore::create(300).value();
    const std::size_t heat_a = a.add_column("heat").value(), heat_b = b.add_column("heat").value();
    const std::size_t n = 1 + rng.bounded(300);
    a.spawn(n);
    b.spawn(n);
    for (std::size_t i = 0; i < n; ++i) {
      a.column(Column::PositionX)[i] = b.column(Column::PositionX)[i] = static_cast<float>(i);
      a.column(heat_a)[i] = b.column(heat_b)[i] = static_cast<float>(1000 + i);
    }
    std::vector<std::uint32_t> dead;
    const std::uint32_t odds = 1 + rng.bounded(4);  // about 1 in `odds` die; all of them when 1
    for (std::uint32_t i = 0; i < n; ++i) {
      if (rng.bounded(odds) == 0) dead.push_back(i);
    }
    a.kill_all(dead);
    for (auto it = dead.rbegin(); it != dead.rend(); ++it) b.kill(*it);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), n - dead.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.column(Column::PositionX)[i], b.column(Column::PositionX)[i]) << round << " " << i;
      ASSERT_EQ(a.column(heat_a)[i], a.column(Column::PositionX)[i] + 1000.0F) << "columns moved together";
    }
  }
}

}  // namespace
}  // namespace kinema::particles

namespace kinema::particles {
namespace {

TEST(ParticleStore, PermuteMovesEveryColumnTogether) {
  auto s = ParticleStore::create(8);
  ASSERT_TRUE(s.has_value());
  const std::size_t user = *s->add_column("tag");
  s->spawn(5);
  for (std::size_t i = 0; i < 5; ++i) {
    s->column(Column::PositionX)[i] = static_cast<float>(i);
    s->column(Column::Age)[i] = 10.0F + static_cast<float>(i);
    s->column(user)[i] = 100.0F + static_cast<float>(i);
  }
  const std::uint32_t order[] = {3, 0, 4, 1, 2};
  s->permute(order);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(s->column(Column::PositionX)[k], static_cast<float>(order[k]));
    EXPECT_EQ(s->column(Column::Age)[k], 10.0F + static_cast<float>(order[k]));
    EXPECT_EQ(s->column(user)[k], 100.0F + static_cast<float>(order[k]));
  }
}

}  // namespace
}  // namespace kinema::particles
