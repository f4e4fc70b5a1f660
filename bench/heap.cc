#include "heap.h"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long long> g_heap_now{0};
std::atomic<long long> g_heap_peak{0};
void CountAlloc(void* p) {
  const long long now = g_heap_now += (long long)malloc_usable_size(p);
  long long peak = g_heap_peak.load();
  while (now > peak && !g_heap_peak.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

namespace vantage::bench {
long long HeapNow() { return g_heap_now.load(); }
void ResetHeapPeak() { g_heap_peak = g_heap_now.load(); }
long long HeapPeak() { return g_heap_peak.load(); }
}  // namespace vantage::bench

// These are the replaceable global allocation functions: malloc and free are what they wrap.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  void* p = std::malloc(size ? size : 1);
  if (p == nullptr) throw std::bad_alloc();
  CountAlloc(p);
  return p;
}
void operator delete(void* p) noexcept {
  if (p == nullptr) return;
  g_heap_now -= (long long)malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
#pragma GCC diagnostic pop
