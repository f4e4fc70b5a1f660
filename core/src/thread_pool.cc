#include "vantage/thread_pool.h"

#include <atomic>
#include <exception>

namespace vantage {

struct ThreadPool::Loop {
  const std::function<void(std::size_t, std::size_t)>* body = nullptr;
  std::size_t count = 0;
  std::atomic<std::size_t> next{0};  // next item to take
  std::size_t done = 0;              // items finished, under done_mutex
  std::mutex done_mutex;
  std::condition_variable all_done;
  std::exception_ptr error;
};

ThreadPool::ThreadPool(std::size_t threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  workers_.reserve(threads);
  for (std::size_t slot = 0; slot < threads; ++slot) {
    workers_.emplace_back([this, slot] { WorkerLoop(slot); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::RunItems(Loop& loop, std::size_t slot) {
  std::size_t finished = 0;
  for (std::size_t i = loop.next++; i < loop.count; i = loop.next++) {
    try {
      (*loop.body)(i, slot);
    } catch (...) {
      std::lock_guard<std::mutex> lock(loop.done_mutex);
      if (!loop.error) loop.error = std::current_exception();
    }
    ++finished;
  }
  if (finished == 0) return;
  std::lock_guard<std::mutex> lock(loop.done_mutex);
  loop.done += finished;
  if (loop.done == loop.count) loop.all_done.notify_all();
}

void ThreadPool::WorkerLoop(std::size_t slot) {
  for (;;) {
    std::shared_ptr<Loop> loop;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [this] { return stopping_ || !loops_.empty(); });
      if (loops_.empty()) return;  // stopping
      loop = loops_.front();
      // A loop whose items are all taken leaves the queue; its caller waits for the rest.
      if (loop->next.load() >= loop->count) {
        loops_.pop_front();
        continue;
      }
    }
    RunItems(*loop, slot);
  }
}

void ThreadPool::ParallelFor(std::size_t count,
                             const std::function<void(std::size_t, std::size_t)>& body) {
  if (count == 0) return;
  auto loop = std::make_shared<Loop>();
  loop->body = &body;
  loop->count = count;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    loops_.push_back(loop);
  }
  work_ready_.notify_all();
  RunItems(*loop, workers_.size());  // the caller's own slot
  {
    std::unique_lock<std::mutex> lock(loop->done_mutex);
    loop->all_done.wait(lock, [&] { return loop->done == loop->count; });
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = loops_.begin(); it != loops_.end(); ++it) {
      if (*it == loop) {
        loops_.erase(it);
        break;
      }
    }
  }
  if (loop->error) std::rethrow_exception(loop->error);
}

void ParallelForOn(ThreadPool* pool, std::size_t count,
                   const std::function<void(std::size_t, std::size_t)>& body) {
  if (pool != nullptr && count > 1) {
    pool->ParallelFor(count, body);
    return;
  }
  for (std::size_t i = 0; i < count; ++i) body(i, 0);
}

}  // namespace vantage
