// The few Prometheus primitives the server needs: a counter and a histogram whose updates are
// single atomic adds (no lock on the RPC path), and a writer of the text exposition
// format (version 0.0.4) for a scrape. Debian ships no Prometheus client library for C++.
#pragma once

#include <atomic>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vantage::server::metrics {

// Adds release and reads acquire: a scrape that reads a later counter (handled) before an earlier
// one (started) sees every start of what it saw handled. On x86 the add is one locked instruction
// whatever its order.
class Counter {
 public:
  void Add(std::uint64_t n = 1) { value_.fetch_add(n, std::memory_order_release); }
  std::uint64_t Value() const { return value_.load(std::memory_order_acquire); }

 private:
  std::atomic<std::uint64_t> value_{0};
};

// Cumulative buckets with fixed upper bounds (ascending); +Inf is implied.
class Histogram {
 public:
  explicit Histogram(std::vector<double> upper_bounds);

  void Observe(double value);

  struct Snapshot {
    std::vector<double> upper_bounds;
    std::vector<std::uint64_t> cumulative;  // per bound, then +Inf (= count)
    double sum = 0;
  };
  // Read without a lock: a scrape during updates may see a bucket before the sum it goes with,
  // as Prometheus clients allow; cumulative counts never decrease.
  Snapshot Read() const;

  // gRPC handling times (go-grpc-prometheus's defaults), seconds.
  static std::vector<double> LatencyBuckets();
  // Short waits (a queue, an fsync): 100 us to 2.5 s.
  static std::vector<double> ShortBuckets();

 private:
  std::vector<double> upper_bounds_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> counts_;  // per bound, then +Inf; not cumulative
  std::atomic<double> sum_{0};
};

using Labels = std::vector<std::pair<std::string_view, std::string_view>>;

// The text format: each family's # HELP and # TYPE once, then its samples.
class TextWriter {
 public:
  void Family(std::string_view name, std::string_view type, std::string_view help);
  void Sample(std::string_view name, const Labels& labels, double value);
  void Sample(std::string_view name, const Labels& labels, std::uint64_t value);
  void HistogramSamples(std::string_view name, const Labels& labels, const Histogram& histogram);
  const std::string& text() const { return text_; }

 private:
  void Name(std::string_view name, const Labels& labels, std::string_view extra_name = {},
            std::string_view extra_value = {});
  std::string text_;
};

}  // namespace vantage::server::metrics
