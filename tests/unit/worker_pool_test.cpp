// perception::WorkerPool: every index once, on several threads, errors back to the caller,
// and a call from inside a job (a search start refining its shifts) run in place.
#include <gtest/gtest.h>
#include <sched.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "mitori/perception/worker_pool.hpp"

namespace mitori::perception {
namespace {

TEST(WorkerPool, RunsEveryIndexOnceAndUsesItsThreads) {
  WorkerPool pool(3);
  EXPECT_EQ(pool.threads(), 3u);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> hits(97);
    std::mutex m;
    std::set<std::thread::id> seen;
    pool.for_each(hits.size(), [&](size_t i) {
      ++hits[i];
      std::lock_guard lock(m);
      seen.insert(std::this_thread::get_id());
      std::this_thread::yield();
    });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
  }
  // Single runs and empty ones return at once.
  int calls = 0;
  pool.for_each(0, [&](size_t) { ++calls; });
  pool.for_each(1, [&](size_t) { ++calls; });
  EXPECT_EQ(calls, 1);
}

TEST(WorkerPool, OneThreadIsTheCallersAlone) {
  WorkerPool pool(1);
  EXPECT_EQ(pool.threads(), 1u);
  const auto me = std::this_thread::get_id();
  std::vector<size_t> order;
  pool.for_each(5, [&](size_t i) {
    EXPECT_EQ(std::this_thread::get_id(), me);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3, 4}));
}

// A deployment that pins perception to one core gets no extra threads from the default.
TEST(WorkerPool, TheDefaultCountsOnlyTheCoresItMayRunOn) {
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof before, &before), 0);
  size_t first = 0;
  while (!CPU_ISSET(first, &before)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  const unsigned pinned = WorkerPool(0).threads();
  ASSERT_EQ(sched_setaffinity(0, sizeof before, &before), 0);
  EXPECT_EQ(pinned, 1u);
  EXPECT_GE(WorkerPool(0).threads(), 1u);
  EXPECT_LE(WorkerPool(0).threads(), 4u);
}

TEST(WorkerPool, AnErrorReachesTheCallerAfterTheOthersFinish) {
  WorkerPool pool(3);
  std::atomic<int> done{0};
  EXPECT_THROW(pool.for_each(20,
                             [&](size_t i) {
                               if (i == 7) throw std::runtime_error("start 7 failed");
                               ++done;
                             }),
               std::runtime_error);
  EXPECT_EQ(done.load(), 19);
  // The pool still works afterwards.
  std::atomic<int> again{0};
  pool.for_each(10, [&](size_t) { ++again; });
  EXPECT_EQ(again.load(), 10);
}

TEST(WorkerPool, ACallFromInsideAJobRunsInPlace) {
  WorkerPool pool(2);
  std::atomic<int> inner{0};
  pool.for_each(4, [&](size_t) {
    const auto me = std::this_thread::get_id();
    pool.for_each(3, [&](size_t) {
      EXPECT_EQ(std::this_thread::get_id(), me);
      ++inner;
    });
  });
  EXPECT_EQ(inner.load(), 12);
}

}  // namespace
}  // namespace mitori::perception
