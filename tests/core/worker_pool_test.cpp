// The worker pool runs every iteration exactly once, however many threads it has, and each
// thread's share of per-thread work once on that thread.
#include "core/worker_pool.h"

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace tocsim::core {
namespace {

TEST(WorkerPool, EveryIterationRunsExactlyOnce) {
  for (const int threads : {1, 2, 8}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (const int n : {0, 1, 7, 1000}) {
      std::vector<std::atomic<int>> hits(n);
      pool.ParallelFor(n, [&](int i) { hits[i].fetch_add(1); });
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << threads << " threads, n " << n;
    }
  }
}

TEST(WorkerPool, ManyLoopsInARowSeeEachOthersResults) {
  WorkerPool pool(4);
  std::vector<long> v(64, 0);
  for (int round = 0; round < 500; ++round) {
    pool.ParallelFor(64, [&](int i) { v[i] += i; });
  }
  for (int i = 0; i < 64; ++i) EXPECT_EQ(v[i], 500L * i);
}

TEST(WorkerPool, EachThreadRunsItsShareOnceOnAThreadOfItsOwn) {
  for (const int threads : {1, 2, 5}) {
    WorkerPool pool(threads);
    std::vector<std::atomic<int>> hits(threads);
    std::vector<std::thread::id> ran_on(threads);
    pool.RunOnEachThread([&](int t) {
      hits[t].fetch_add(1);
      ran_on[t] = std::this_thread::get_id();
    });
    // the caller is thread 0; every share ran once, each on a different thread
    EXPECT_EQ(ran_on[0], std::this_thread::get_id());
    for (int t = 0; t < threads; ++t) EXPECT_EQ(hits[t].load(), 1) << threads << " threads";
    EXPECT_EQ(std::set<std::thread::id>(ran_on.begin(), ran_on.end()).size(),
              static_cast<std::size_t>(threads));
  }
}

TEST(WorkerPool, PerThreadRunsAndLoopsInARowSeeEachOthersResults) {
  WorkerPool pool(3);
  std::vector<long> v(3, 0), w(30, 0);
  for (int round = 0; round < 300; ++round) {
    pool.RunOnEachThread([&](int t) { v[t] += t + 1; });
    pool.ParallelFor(30, [&](int i) { w[i] += v[i % 3]; });
  }
  for (int t = 0; t < 3; ++t) EXPECT_EQ(v[t], 300L * (t + 1));
  // round r adds v after r + 1 per-thread runs: (t + 1) (1 + 2 + ... + 300)
  for (int i = 0; i < 30; ++i) EXPECT_EQ(w[i], (i % 3 + 1) * 300L * 301 / 2);
}

TEST(WorkerPool, ZeroMeansAllHardwareThreads) {
  EXPECT_EQ(ResolveThreads(0), HardwareThreads());
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_GE(HardwareThreads(), 1);
}

}  // namespace
}  // namespace tocsim::core
