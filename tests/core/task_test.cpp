// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/task.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

namespace kinema {
namespace {

TEST(TaskSystem, VisitsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    TaskSystem tasks(threads);
    for (std::size_t count : {0u, 1u, 7u, 1000u, 4097u}) {
      std::vector<std::atomic<int>> hits(count);
      tasks.parallel_for(count, 64, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
      });
      for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << "threads " << threads << " index " << i;
    }
  }
}

TEST(TaskSystem, GivesTheSameSumOnAnyThreadCount) {
  std::vector<double> data(100000);
  std::iota(data.begin(), data.end(), 0.0);
  auto sum_with = [&](int threads) {
    TaskSystem tasks(threads);
    std::vector<double> partial((data.size() + 999) / 1000);
    tasks.parallel_for(data.size(), 1000, [&](std::size_t b, std::size_t e) {
      double s = 0.0;
      for (std::size_t i = b; i < e; ++i) s += data[i];
      partial[b / 1000] = s;
    });
    return std::accumulate(partial.begin(), partial.end(), 0.0);
  };
  EXPECT_EQ(sum_with(1), sum_with(3));
}

TEST(TaskSystem, RethrowsAnExceptionFromTheLoopBody) {
  TaskSystem tasks(2);
  EXPECT_THROW(tasks.parallel_for(100, 1,
                                  [](std::size_t b, std::size_t) {
                                    if (b == 42) throw std::runtime_error("chunk 42");
                                  }),
               std::runtime_error);
  // The system is still usable afterwards.
  std::atomic<int> n{0};
  tasks.parallel_for(10, 1, [&](std::size_t, std::size_t) { n.fetch_add(1); });
  EXPECT_EQ(n.load(), 10);
}

// Loops back to back (the workers catch each one while spinning) and loops after pauses longer than
// the workers spin (they sleep and are woken): every chunk of every loop runs exactly once, and
// nothing hangs.
TEST(TaskSystem, RunsLoopsBackToBackAndAfterPauses) {
  for (int threads : {2, 4}) {
    TaskSystem tasks(threads);
    std::vector<int> hits(64, 0);
    for (int loop = 0; loop < 3000; ++loop) {
      tasks.parallel_for(hits.size(), 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) ++hits[i];  // each index has one chunk: no race
      });
      if (loop % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i], 3000) << "threads " << threads << " index " << i;
  }
}

// Workers really take part: with four threads, a loop of chunks that each wait for the others to
// start finishes only if at least two threads run chunks at once.
TEST(TaskSystem, RunsChunksOnSeveralThreadsAtOnce) {
  TaskSystem tasks(4);
  std::atomic<int> started{0};
  std::atomic<bool> overlapped{false};
  tasks.parallel_for(4, 1, [&](std::size_t, std::size_t) {
    started.fetch_add(1);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (started.load() < 2 && std::chrono::steady_clock::now() < until) {
    }
    if (started.load() >= 2) overlapped.store(true);
  });
  EXPECT_TRUE(overlapped.load());
}

TEST(TaskSystem, ReportsItsThreadCount) {
  EXPECT_EQ(TaskSystem(1).thread_count(), 1);
  EXPECT_GE(TaskSystem().thread_count(), 1);
}

}  // namespace
}  // namespace kinema
