// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The three neighbour structures against brute force: exactly the same sets, on random points, on
// lattices (where many pairs sit at exactly the radius), on degenerate clouds, for queries from
// outside, on one and on two threads.
#include <algorithm>
#include <random>
#include <vector>

#include <cmath>
#include <limits>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "kinema/core/task.h"
#include "kinema/sph/neighbours.h"

namespace kinema::sph {
namespace {

struct Cloud {
  std::vector<float> x, y, z;
  [[nodiscard]] PointSet points() const { return {x.data(), y.data(), z.data(), static_cast<std::uint32_t>(x.size())}; }
  void add(float a, float b, float c) {
    x.push_back(a);
    y.push_back(b);
    z.push_back(c);
  }
};

Cloud random_cloud(std::uint32_t n, float side, std::uint32_t seed, float offset = 0.0F) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(offset, offset + side);
  Cloud c;
  for (std::uint32_t i = 0; i < n; ++i) c.add(u(rng), u(rng), u(rng));
  return c;
}

Cloud lattice(int nx, int ny, int nz, float s, glm::vec3 origin = glm::vec3(0.0F)) {
  Cloud c;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) c.add(origin.x + s * i, origin.y + s * j, origin.z + s * k);
    }
  }
  return c;
}

std::vector<std::vector<std::uint32_t>> sorted_sets(const NeighbourLists& lists) {
  std::vector<std::vector<std::uint32_t>> sets(lists.size());
  for (std::uint32_t i = 0; i < lists.size(); ++i) {
    const auto s = lists.of(i);
    sets[i].assign(s.begin(), s.end());
    std::sort(sets[i].begin(), sets[i].end());
  }
  return sets;
}

constexpr NeighbourStructure kAll[] = {NeighbourStructure::HashedGrid, NeighbourStructure::KdTree, NeighbourStructure::Octree};

void expect_same_as_brute_force(const Cloud& cloud, float radius, TaskSystem* tasks = nullptr) {
  NeighbourLists expected_lists;
  brute_force_neighbours(cloud.points(), radius, expected_lists);
  const auto expected = sorted_sets(expected_lists);
  for (const NeighbourStructure kind : kAll) {
    auto search = make_neighbour_search(kind);
    ASSERT_TRUE(search->build(cloud.points(), radius, tasks).has_value()) << to_string(kind);
    NeighbourLists lists;
    search->find_all(lists, tasks);
    ASSERT_EQ(lists.size(), cloud.x.size());
    EXPECT_EQ(lists.total(), expected_lists.total()) << to_string(kind);
    // total() counts the lists' entries only, and the last list may be read kSlack entries on (the
    // fluid's pair sums go four at a time): zeros there.
    std::uint64_t counted = 0;
    for (std::uint32_t i = 0; i < lists.size(); ++i) counted += lists.count(i);
    EXPECT_EQ(lists.total(), counted) << to_string(kind);
    const std::uint32_t* end = nullptr;  // past the list that ends last in memory
    for (std::uint32_t i = 0; i < lists.size(); ++i) end = std::max(end, lists.of(i).data() + lists.count(i));
    if (end != nullptr) {
      for (std::uint32_t k = 0; k < NeighbourLists::kSlack; ++k) EXPECT_EQ(end[k], 0U) << to_string(kind);
    }
    const auto got = sorted_sets(lists);
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << to_string(kind) << " point " << i;
  }
}

TEST(NeighbourSearch, AllStructuresFindExactlyTheBruteForceSetsOnRandomPoints) {
  // 4000 points in a 1 m cube, radius for about 30 neighbours.
  expect_same_as_brute_force(random_cloud(4000, 1.0F, 1), 0.12F);
  // Far from the origin and partly negative: cells on both sides of zero.
  expect_same_as_brute_force(random_cloud(2000, 2.0F, 2, -1.0F), 0.2F);
  expect_same_as_brute_force(random_cloud(1500, 0.5F, 3, 1000.0F), 0.05F);
}

TEST(NeighbourSearch, AllStructuresFindExactlyTheBruteForceSetsOnLattices) {
  // Spacing s and radius 2 s: pairs at exactly the radius, whose rounding decides membership; every
  // structure must round as brute force does.
  expect_same_as_brute_force(lattice(14, 12, 10, 0.01F), 0.02F);
  expect_same_as_brute_force(lattice(10, 10, 10, 0.1F, {-0.45F, 0.3F, -2.0F}), 0.2F);
  expect_same_as_brute_force(lattice(12, 12, 12, 0.01F), 0.03F);
}

TEST(NeighbourSearch, HandlesDegenerateClouds) {
  Cloud same;
  for (int i = 0; i < 60; ++i) same.add(0.5F, 0.5F, 0.5F);
  expect_same_as_brute_force(same, 0.1F);
  Cloud plane = lattice(40, 40, 1, 0.01F);
  expect_same_as_brute_force(plane, 0.025F);
  Cloud one;
  one.add(1.0F, 2.0F, 3.0F);
  expect_same_as_brute_force(one, 0.5F);
  expect_same_as_brute_force(Cloud{}, 0.5F);
}

TEST(NeighbourSearch, TwoThreadsFindTheSameSets) {
  // 30 000 points, so that both threads get many chunks. Brute force over every pair (9e8 tests)
  // took minutes under AddressSanitizer: every structure's two-thread sets are checked against one
  // thread's for every point, and against brute force for every seventh point.
  const Cloud cloud = random_cloud(30000, 1.0F, 4);
  constexpr float kRadius = 0.05F;
  Cloud sample;
  for (std::size_t i = 0; i < cloud.x.size(); i += 7) sample.add(cloud.x[i], cloud.y[i], cloud.z[i]);
  NeighbourLists brute_lists;
  brute_force_neighbours(cloud.points(), sample.points(), kRadius, brute_lists);
  auto brute = sorted_sets(brute_lists);
  for (std::size_t k = 0; k < brute.size(); ++k) {  // from other points, each sample finds itself too
    const auto self = std::find(brute[k].begin(), brute[k].end(), static_cast<std::uint32_t>(k * 7));
    ASSERT_NE(self, brute[k].end());
    brute[k].erase(self);
  }
  TaskSystem tasks(2);
  for (const NeighbourStructure kind : kAll) {
    auto one = make_neighbour_search(kind);
    auto two = make_neighbour_search(kind);
    ASSERT_TRUE(one->build(cloud.points(), kRadius).has_value()) << to_string(kind);
    ASSERT_TRUE(two->build(cloud.points(), kRadius, &tasks).has_value()) << to_string(kind);
    NeighbourLists one_lists;
    NeighbourLists two_lists;
    one->find_all(one_lists);
    two->find_all(two_lists, &tasks);
    ASSERT_EQ(two_lists.size(), cloud.x.size()) << to_string(kind);
    EXPECT_EQ(two_lists.total(), one_lists.total()) << to_string(kind);
    const auto want = sorted_sets(one_lists);
    const auto got = sorted_sets(two_lists);
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i], want[i]) << to_string(kind) << " point " << i;
      if (i % 7 == 0) {
        ASSERT_EQ(got[i], brute[i / 7]) << to_string(kind) << " point " << i;
      }
    }
  }
}

TEST(NeighbourSearch, QueriesFromOtherPointsMatchBruteForce) {
  const Cloud points = random_cloud(3000, 1.0F, 5);
  Cloud queries = random_cloud(800, 1.6F, 6, -0.3F);  // partly outside the points' box
  queries.add(50.0F, 0.0F, 0.0F);                     // far away
  queries.add(-1.0e9F, 1.0e9F, 0.0F);                 // very far away
  NeighbourLists expected_lists;
  brute_force_neighbours(points.points(), queries.points(), 0.1F, expected_lists);
  const auto expected = sorted_sets(expected_lists);
  TaskSystem tasks(2);
  for (const NeighbourStructure kind : kAll) {
    auto search = make_neighbour_search(kind);
    ASSERT_TRUE(search->build(points.points(), 0.1F).has_value());
    NeighbourLists lists;
    search->find(queries.points(), lists, &tasks);
    const auto got = sorted_sets(lists);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << to_string(kind) << " query " << i;
  }
}

TEST(HashedGrid, GivesTheZCurveOrderAndFindsItSortedAfterwards) {
  const Cloud cloud = random_cloud(5000, 1.0F, 7);
  HashedGrid grid;
  ASSERT_TRUE(grid.build(cloud.points(), 0.1F).has_value());
  ASSERT_FALSE(grid.was_sorted());
  const auto order = grid.z_order();
  ASSERT_EQ(order.size(), cloud.x.size());
  std::vector<std::uint32_t> seen(order.begin(), order.end());
  std::sort(seen.begin(), seen.end());
  for (std::uint32_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], i);  // a permutation
  Cloud sorted;
  for (const std::uint32_t i : order) sorted.add(cloud.x[i], cloud.y[i], cloud.z[i]);
  ASSERT_TRUE(grid.build(sorted.points(), 0.1F).has_value());
  EXPECT_TRUE(grid.was_sorted());
  // Consecutive points along the curve are close: the mean step is a small fraction of the box.
  double step = 0.0;
  for (std::size_t k = 1; k < sorted.x.size(); ++k) {
    step += std::hypot(sorted.x[k] - sorted.x[k - 1], sorted.y[k] - sorted.y[k - 1], sorted.z[k] - sorted.z[k - 1]);
  }
  // Within a cell the order is the input's, so steps are about a cell (0.1 m); in random order 0.66.
  EXPECT_LT(step / static_cast<double>(sorted.x.size() - 1), 0.15);
  expect_same_as_brute_force(sorted, 0.1F);
}

TEST(NeighbourSearch, RefusesCoordinatesThatAreNotFiniteAndBadRadii) {
  Cloud cloud = random_cloud(100, 1.0F, 8);
  cloud.y[42] = std::numeric_limits<float>::quiet_NaN();
  for (const NeighbourStructure kind : kAll) {
    auto search = make_neighbour_search(kind);
    const Status s = search->build(cloud.points(), 0.1F);
    ASSERT_FALSE(s.has_value()) << to_string(kind);
    EXPECT_NE(s.error().message.find("point 42"), std::string::npos) << s.error().message;
    EXPECT_FALSE(search->build(random_cloud(10, 1.0F, 9).points(), 0.0F).has_value());
    EXPECT_FALSE(search->build(random_cloud(10, 1.0F, 9).points(), -1.0F).has_value());
  }
}

TEST(HashedGrid, RefusesASpreadOfOverAMillionCells) {
  Cloud cloud;
  cloud.add(0.0F, 0.0F, 0.0F);
  cloud.add(2.0e4F, 0.0F, 0.0F);
  HashedGrid grid;
  const Status s = grid.build(cloud.points(), 0.01F);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("search radii"), std::string::npos) << s.error().message;
  EXPECT_TRUE(grid.build(cloud.points(), 0.1F).has_value());  // 200 000 cells: fine
}

}  // namespace
}  // namespace kinema::sph
