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
#include <chrono>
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
  std::atomic<std::size_t> done{0};  // chunks finished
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
// A hint to the core that this thread is spinning (natively x86's pause; nothing in wasm).
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// How long a worker spins for the next loop before it sleeps on the condition variable. The fluid's
// solvers run a few dozen short loops a step with little serial work between them; waking a
// sleeping thread takes tens of microseconds (a futex natively, Atomics.wait in a wasm worker), as
// long as a small loop's work.
constexpr std::chrono::microseconds kSpinFor{200};

// The caller's lock of the pool: natively a plain lock; in wasm a spin on try_lock, since a
// contended lock waits on a futex, which the page's thread must not do.
std::lock_guard<std::mutex> caller_lock(std::mutex& m) {
#if defined(__EMSCRIPTEN_PTHREADS__)
  while (!m.try_lock()) cpu_relax();
#else
  m.lock();
#endif
  return std::lock_guard<std::mutex>(m, std::adopt_lock);
}
#endif

}  // namespace

#if KINEMA_HAS_THREADS
// The job is published through atomics: the caller stores it and bumps `generation`; a worker
// counts itself `active` before it loads the job, and the caller clears the job before it waits for
// `active` to reach zero, so (all sequentially consistent) no worker can hold a job that has gone.
// The mutex and condition variable are for sleeping only: a worker that has spun kSpinFor without a
// new generation counts itself a sleeper and waits; the caller notifies only when there are any.
struct TaskSystem::Pool {
  std::vector<std::thread> workers;
  std::mutex mutex;
  std::condition_variable wake;
  std::atomic<Job*> job{nullptr};
  std::atomic<std::uint64_t> generation{0};
  std::atomic<int> active{0};
  std::atomic<int> sleepers{0};
  std::atomic<bool> stop{false};

  explicit Pool(int worker_count) {
    for (int i = 0; i < worker_count; ++i) workers.emplace_back([this] { loop(); });
  }
  ~Pool() {
    {
      const std::lock_guard<std::mutex> lock = caller_lock(mutex);
      stop.store(true);
    }
    wake.notify_all();
    for (auto& w : workers) w.join();
  }
  void publish(Job* j) {
    job.store(j);
    generation.fetch_add(1);
    if (sleepers.load() > 0) {
      { const std::lock_guard<std::mutex> lock = caller_lock(mutex); }
      wake.notify_all();
    }
  }
  // Called by the caller once its own work() is over: waits until every chunk is done and no
  // worker is left inside the job.
  void retire(Job& j) {
    for (unsigned spins = 0; j.done.load() != j.chunks; ++spins) {
      cpu_relax();
#if !defined(__EMSCRIPTEN_PTHREADS__)
      if (spins > 4096) std::this_thread::yield();
#endif
    }
    job.store(nullptr);
    while (active.load() != 0) cpu_relax();
  }
  void loop() {
    std::uint64_t seen = 0;
    for (;;) {
      std::uint64_t g = generation.load();
      if (g == seen && !stop.load()) {
        const auto until = std::chrono::steady_clock::now() + kSpinFor;
        for (unsigned spins = 1; g == seen && !stop.load(); ++spins) {
          cpu_relax();
          g = generation.load();
          if (spins % 64 == 0 && std::chrono::steady_clock::now() > until) break;
        }
      }
      if (g == seen && !stop.load()) {
        std::unique_lock<std::mutex> lock(mutex);
        sleepers.fetch_add(1);
        wake.wait(lock, [&] { return stop.load() || generation.load() != seen; });
        sleepers.fetch_sub(1);
        g = generation.load();
      }
      if (stop.load()) return;
      seen = g;
      active.fetch_add(1);
      if (Job* current = job.load()) current->done.fetch_add(current->work());
      active.fetch_sub(1);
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
    pool_->publish(&job);
    job.done.fetch_add(job.work());
    pool_->retire(job);
  } else {
    job.work();
  }
#else
  job.work();
#endif
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace kinema
