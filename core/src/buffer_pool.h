// Buffers kept from one scan to the next (of any model or session). A fresh buffer pays a page
// fault for the first touch of each of its pages, and on a virtual machine that is several
// microseconds a page: filling 6.7 MB (a 640x480 scan's rays without a return) took 13-17 ms
// fresh and 0.3 ms reused on this project's machine. A pool keeps as many buffers as are in use at once,
// each while it holds at most its cap.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace vantage::internal {

template <typename Buffer>
class BufferPool {
 public:
  using Bytes = std::size_t (*)(const Buffer&);
  BufferPool(std::size_t max_bytes, Bytes bytes) : max_bytes_(max_bytes), bytes_(bytes) {}

  // A buffer as the last user left it (its contents are the new user's to reset), or a new one.
  std::unique_ptr<Buffer> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<Buffer>();
    std::unique_ptr<Buffer> buffer = std::move(free_.back());
    free_.pop_back();
    return buffer;
  }
  void GiveBack(std::unique_ptr<Buffer> buffer) {
    if (buffer == nullptr || bytes_(*buffer) > max_bytes_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(buffer));
  }

  // A buffer taken for a scope.
  class Lease {
   public:
    explicit Lease(BufferPool& pool) : pool_(pool), buffer_(pool.Take()) {}
    ~Lease() { pool_.GiveBack(std::move(buffer_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Buffer& operator*() const { return *buffer_; }
    Buffer* operator->() const { return buffer_.get(); }

   private:
    BufferPool& pool_;
    std::unique_ptr<Buffer> buffer_;
  };

 private:
  const std::size_t max_bytes_;
  const Bytes bytes_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Buffer>> free_;
};

// The bytes a vector's storage holds.
template <typename Vector>
std::size_t VectorBytes(const Vector& vector) {
  return vector.capacity() * sizeof(typename Vector::value_type);
}

}  // namespace vantage::internal
