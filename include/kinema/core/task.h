// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#pragma once
// TaskSystem: parallel loops over index ranges. Natively it owns a pool of worker threads; the
// calling thread works too, so TaskSystem(1) runs everything inline. In WebAssembly built without
// -pthread there are no threads and every loop runs inline on one thread.
#include <cstddef>
#include <functional>
#include <memory>

namespace kinema {

class TaskSystem {
 public:
  /// Body of a parallel loop: handles the items [begin, end).
  using RangeFn = std::function<void(std::size_t begin, std::size_t end)>;

  /// A system with `threads` threads in all, the caller's included (0: one per hardware thread).
  explicit TaskSystem(int threads = 0);
  ~TaskSystem();
  TaskSystem(const TaskSystem&) = delete;
  TaskSystem& operator=(const TaskSystem&) = delete;

  /// Threads that take part in a loop, the caller's included (>= 1).
  [[nodiscard]] int thread_count() const noexcept;

  /// Runs fn over [0, count) in chunks of at most `grain` items (grain >= 1) and returns when every
  /// chunk is done. Chunks may run in any order and on any thread. An exception thrown by fn is
  /// rethrown here (the first one, after all chunks have stopped).
  void parallel_for(std::size_t count, std::size_t grain, const RangeFn& fn);

  /// Threads available on this machine (1 in wasm without threads).
  static int hardware_threads() noexcept;

 private:
  struct Pool;
  std::unique_ptr<Pool> pool_;
  int threads_ = 1;
};

}  // namespace kinema
