#pragma once
/// \file A fixed set of worker threads that share the iterations of a loop with the calling thread.
/// Used by the engines to step independent work (Bullet islands, blocks of ideal-model robots) on
/// all cores. Which thread runs which iteration is not fixed, so an iteration must touch only its
/// own data: results then do not depend on the thread count. RunOnEachThread instead gives each
/// thread one call, for work the caller keeps on the same thread from one loop to the next.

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
  /// Runs fn(t) once on each thread t in [0, threads()) (t = 0 is the caller) and returns when all
  /// are done: one hand-off and one wait, for work the caller has already split by thread (such
  /// as islands assigned to threads for as long as they last). fn must not throw. Not reentrant.
  void RunOnEachThread(const std::function<void(int)>& fn);

 private:
  void WorkerLoop(int thread);
  void RunIterations();
  // starts the workers on the current loop (fn_, n_ or per_thread_ set) under the mutex
  void Start();
  void WaitForWorkers();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_ = 0;  ///< bumped for every ParallelFor; guarded by mutex_
  int busy_workers_ = 0;          ///< workers still inside the current loop; guarded by mutex_
  bool stopping_ = false;
  const std::function<void(int)>* fn_ = nullptr;
  bool per_thread_ = false;  ///< the current loop is RunOnEachThread's: fn_(thread), not iterations
  int n_ = 0;
  std::atomic<int> next_{0};
};

/// The block of robots a team is split into for work on several threads: the ideal engine's
/// steps, the tick loop's phases and the built-in laws' loops. A block's results kept apart and
/// combined in block order, or a sum taken in robot order, do not depend on the thread count.
inline constexpr int kRobotBlock = 16384;

/// fn(block, begin, end) for each block [begin, end) of `block` items out of n (the last block may
/// be shorter), on `pool`'s threads, or in order on the caller's when `pool` is null or there is
/// one block. A block's results kept apart and combined in block order do not depend on the
/// thread count.
template <typename Fn>
void ForEachBlock(WorkerPool* pool, int n, int block, const Fn& fn) {
  const int blocks = (n + block - 1) / block;
  const auto run = [&](int b) { fn(b, b * block, b * block + block < n ? b * block + block : n); };
  if (pool == nullptr || blocks <= 1) {
    for (int b = 0; b < blocks; ++b) run(b);
    return;
  }
  pool->ParallelFor(blocks, run);
}

}  // namespace tocsim::core
