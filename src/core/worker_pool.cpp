#include "core/worker_pool.h"

#include <algorithm>

#include "core/check.h"

namespace tocsim::core {

int HardwareThreads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

int ResolveThreads(int requested) { return requested > 0 ? requested : HardwareThreads(); }

WorkerPool::WorkerPool(int threads) {
  TOCSIM_CHECK(threads >= 1);
  workers_.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { WorkerLoop(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void WorkerPool::RunIterations() {
  for (int i = next_.fetch_add(1, std::memory_order_relaxed); i < n_;
       i = next_.fetch_add(1, std::memory_order_relaxed)) {
    (*fn_)(i);
  }
}

void WorkerPool::WorkerLoop(int thread) {
  std::uint64_t seen = 0;
  for (;;) {
    bool per_thread = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      per_thread = per_thread_;
    }
    if (per_thread) {
      (*fn_)(thread);
    } else {
      RunIterations();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_workers_ == 0) done_.notify_one();
    }
  }
}

void WorkerPool::Start() {
  busy_workers_ = static_cast<int>(workers_.size());
  ++generation_;
}

void WorkerPool::WaitForWorkers() {
  // the mutex orders every worker's writes before the caller reads the results
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_workers_ == 0; });
  fn_ = nullptr;
}

void WorkerPool::ParallelFor(int n, const std::function<void(int)>& fn) {
  // one iteration or no workers: no hand-off is worth its cost
  if (workers_.empty() || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    per_thread_ = false;
    n_ = n;
    next_.store(0, std::memory_order_relaxed);
    Start();
  }
  start_.notify_all();
  RunIterations();
  WaitForWorkers();
}

void WorkerPool::RunOnEachThread(const std::function<void(int)>& fn) {
  if (workers_.empty()) {
    fn(0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    per_thread_ = true;
    Start();
  }
  start_.notify_all();
  fn(0);
  WaitForWorkers();
}

}  // namespace tocsim::core
