#include "vantage/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

namespace vantage {
namespace {

TEST(ThreadPool, RunsEveryItemExactlyOnce) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.slots(), 4u);
  std::vector<std::atomic<int>> hits(1000);
  pool.ParallelFor(hits.size(), [&](std::size_t i, std::size_t slot) {
    ASSERT_LT(slot, 4u);
    ++hits[i];
  });
  for (const auto& count : hits) EXPECT_EQ(count.load(), 1);
  pool.ParallelFor(0, [](std::size_t, std::size_t) { FAIL(); });
}

TEST(ThreadPool, NoSlotRunsTwoItemsAtOnce) {
  ThreadPool pool(3);
  std::vector<std::atomic<int>> busy(pool.slots());
  std::atomic<bool> overlap{false};
  pool.ParallelFor(200, [&](std::size_t, std::size_t slot) {
    if (busy[slot]++ != 0) overlap = true;
    std::this_thread::yield();
    --busy[slot];
  });
  EXPECT_FALSE(overlap.load());
}

TEST(ThreadPool, RethrowsTheBodysException) {
  ThreadPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.ParallelFor(50,
                                [&](std::size_t i, std::size_t) {
                                  ++ran;
                                  if (i == 7) throw std::runtime_error("boom");
                                }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 50);  // the others still ran
  // The pool is still usable.
  std::atomic<int> after{0};
  pool.ParallelFor(10, [&](std::size_t, std::size_t) { ++after; });
  EXPECT_EQ(after.load(), 10);
}

TEST(ThreadPool, ConcurrentLoopsFromSeveralThreadsAllFinish) {
  ThreadPool pool(2);
  std::atomic<long> total{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&] {
      for (int round = 0; round < 20; ++round) {
        pool.ParallelFor(100, [&](std::size_t i, std::size_t) { total += long(i); });
      }
    });
  }
  for (std::thread& caller : callers) caller.join();
  EXPECT_EQ(total.load(), 4L * 20 * 4950);
}

}  // namespace
}  // namespace vantage
