// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/core/task.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>

#include "kinema/core/assert.h"

#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
#define KINEMA_HAS_THREADS 0
#else
#define KINEMA_HAS_THREADS 1
#include <condition_variable>
#include <cstdint>
#include <thread>
#include <vector>
#endif

namespace kinema {

namespace {

// One parallel_for call: workers and the caller pull chunk indices from `next` until none is left.
struct Job {
  const TaskSystem::RangeFn* fn = nullptr;
  std::size_t count = 0;
  std::size_t grain = 1;
  std::size_t chunks = 0;
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;  // chunks finished; guarded by the pool's mutex
  std::mutex error_mutex;
  std::exception_ptr error;

  // Runs chunks until none is left; returns how many this thread ran.
  std::size_t work() {
    std::size_t ran = 0;
    for (std::size_t c = next.fetch_add(1); c < chunks; c = next.fetch_add(1)) {
      const std::size_t begin = c * grain;
      const std::size_t end = std::min(count, begin + grain);
      try {
        (*fn)(begin, end);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
      ++ran;
    }
    return ran;
  }
};

#if KINEMA_HAS_THREADS
// The caller's lock of the pool: natively a plain lock; in wasm a spin on try_lock, since a
// contended lock waits on a futex, which the page's thread must not do.
std::lock_guard<std::mutex> caller_lock(std::mutex& m) {
#if defined(__EMSCRIPTEN_PTHREADS__)
  while (!m.try_lock()) {
  }
#else
  m.lock();
#endif
  return std::lock_guard<std::mutex>(m, std::adopt_lock);
}
#endif

}  // namespace

#if KINEMA_HAS_THREADS
struct TaskSystem::Pool {
  std::vector<std::thread> workers;
  std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable finished;
  Job* job = nullptr;
  int active = 0;  // workers inside job->work(); the job must outlive them
  std::uint64_t generation = 0;
  bool stop = false;

  explicit Pool(int worker_count) {
    for (int i = 0; i < worker_count; ++i) workers.emplace_back([this] { loop(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    wake.notify_all();
    for (auto& w : workers) w.join();
  }
  void loop() {
    std::uint64_t seen = 0;
    for (;;) {
      Job* current = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return stop || (job != nullptr && generation != seen); });
        if (stop) return;
        seen = generation;
        current = job;
        ++active;
      }
      const std::size_t ran = current->work();
      {
        std::lock_guard<std::mutex> lock(mutex);
        current->done += ran;
        --active;
      }
      finished.notify_all();
    }
  }
};
#else
struct TaskSystem::Pool {};
#endif

TaskSystem::TaskSystem(int threads) {
  threads_ = threads > 0 ? threads : hardware_threads();
#if KINEMA_HAS_THREADS
  if (threads_ > 1) pool_ = std::make_unique<Pool>(threads_ - 1);
#else
  threads_ = 1;
#endif
}

TaskSystem::~TaskSystem() = default;

int TaskSystem::thread_count() const noexcept { return threads_; }

int TaskSystem::hardware_threads() noexcept {
#if KINEMA_HAS_THREADS
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
#else
  return 1;
#endif
}

void TaskSystem::parallel_for(std::size_t count, std::size_t grain, const RangeFn& fn) {
  KINEMA_ASSERT(grain >= 1, "parallel_for needs a grain of at least one item");
  if (count == 0) return;
  grain = std::max<std::size_t>(grain, 1);
  Job job;
  job.fn = &fn;
  job.count = count;
  job.grain = grain;
  job.chunks = (count + grain - 1) / grain;
#if KINEMA_HAS_THREADS
  if (pool_ && job.chunks > 1) {
    {
      const std::lock_guard<std::mutex> lock = caller_lock(pool_->mutex);
      pool_->job = &job;
      ++pool_->generation;
    }
    pool_->wake.notify_all();
    const std::size_t ran = job.work();
#if defined(__EMSCRIPTEN_PTHREADS__)
    // The caller is usually the page's thread, which must not wait on a futex (Emscripten warns,
    // and spins there anyway): it spins itself until the workers are out of the job, checking under
    // the lock so that none can pick the job up after it is gone.
    bool first = true;
    for (;;) {
      const std::lock_guard<std::mutex> lock = caller_lock(pool_->mutex);
      if (first) job.done += ran;
      first = false;
      if (pool_->active == 0 && job.done == job.chunks) {
        pool_->job = nullptr;
        break;
      }
    }
#else
    std::unique_lock<std::mutex> lock(pool_->mutex);
    job.done += ran;
    pool_->finished.wait(lock, [&] { return pool_->active == 0 && job.done == job.chunks; });
    pool_->job = nullptr;
#endif
  } else {
    job.work();
  }
#else
  job.work();
#endif
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace kinema
