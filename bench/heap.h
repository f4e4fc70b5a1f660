// Heap accounting for the benchmarks' memory figures: every operator new/delete of the process is
// counted (heap.cc replaces the global allocation functions).
#pragma once

namespace vantage::bench {

long long HeapNow();
// Starts a new peak at the current heap size.
void ResetHeapPeak();
long long HeapPeak();

// The peak heap growth (bytes) while `work` runs.
template <typename Work>
long long PeakHeap(const Work& work) {
  const long long base = HeapNow();
  ResetHeapPeak();
  work();
  return HeapPeak() - base;
}

}  // namespace vantage::bench
