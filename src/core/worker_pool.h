#pragma once
/// \file A fixed set of worker threads that share the iterations of a loop with the calling thread.
/// Used by the engines to step independent work (Bullet islands, blocks of ideal-model robots) on
/// all cores. Which thread runs which iteration is not fixed, so an iteration must touch only its
/// own data: results then do not depend on the thread count.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tocsim::core {

/// The number of hardware threads (std::thread::hardware_concurrency), at least 1.
int HardwareThreads();

/// `requested` threads, or all hardware threads when `requested` is 0 or negative.
int ResolveThreads(int requested);

class WorkerPool {
 public:
  /// `threads` in total, the caller included (threads - 1 workers are started); at least 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs fn(i) for every i in [0, n) on the pool's threads and returns when all are done.
  /// Iterations are handed out one at a time in index order. fn must not throw. Not reentrant.
  void ParallelFor(int n, const std::function<void(int)>& fn);

 private:
  void WorkerLoop();
  void RunIterations();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_ = 0;  ///< bumped for every ParallelFor; guarded by mutex_
  int busy_workers_ = 0;          ///< workers still inside the current loop; guarded by mutex_
  bool stopping_ = false;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};
};

}  // namespace tocsim::core
