// A fixed pool of worker threads for data-parallel loops. Several loops may run at once (one per
// plan request): workers take items from any of them, and each caller works on its own loop too,
// so a loop always progresses and concurrent requests share the cores instead of queueing.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace vantage {

class ThreadPool {
 public:
  // threads == 0: one per hardware thread.
  explicit ThreadPool(std::size_t threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  std::size_t size() const { return workers_.size(); }
  // Distinct values of ParallelFor's `slot` argument: the workers plus the calling thread.
  std::size_t slots() const { return workers_.size() + 1; }

  // Runs body(i, slot) for every i in [0, count) and returns when all are done. Within one loop,
  // no two items run at once with the same slot (in [0, slots())), so slot can index per-thread
  // scratch. The first exception thrown by body is rethrown here once the loop has finished.
  void ParallelFor(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body);

 private:
  struct Loop;
  void WorkerLoop(std::size_t slot);
  static void RunItems(Loop& loop, std::size_t slot);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::deque<std::shared_ptr<Loop>> loops_;  // loops with items not yet taken
  bool stopping_ = false;
};

// `pool`'s ParallelFor, or without a pool (or for a single item) body(i, 0) in the calling thread.
void ParallelForOn(ThreadPool* pool, std::size_t count,
                   const std::function<void(std::size_t, std::size_t)>& body);

}  // namespace vantage
