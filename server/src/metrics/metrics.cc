#include "metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace vantage::server::metrics {

Histogram::Histogram(std::vector<double> upper_bounds)
    : upper_bounds_(std::move(upper_bounds)),
      counts_(new std::atomic<std::uint64_t>[upper_bounds_.size() + 1]) {
  if (!std::is_sorted(upper_bounds_.begin(), upper_bounds_.end())) {
    throw std::logic_error("histogram bounds must ascend");
  }
  for (std::size_t i = 0; i <= upper_bounds_.size(); ++i) counts_[i] = 0;
}

void Histogram::Observe(double value) {
  // The first bound at or above the value (Prometheus buckets are "less than or equal").
  const std::size_t bucket = std::size_t(
      std::lower_bound(upper_bounds_.begin(), upper_bounds_.end(), value) - upper_bounds_.begin());
  counts_[bucket].fetch_add(1, std::memory_order_relaxed);
  sum_.fetch_add(value, std::memory_order_relaxed);
}

Histogram::Snapshot Histogram::Read() const {
  Snapshot snapshot;
  snapshot.upper_bounds = upper_bounds_;
  std::uint64_t running = 0;
  for (std::size_t i = 0; i <= upper_bounds_.size(); ++i) {
    running += counts_[i].load(std::memory_order_relaxed);
    snapshot.cumulative.push_back(running);
  }
  snapshot.sum = sum_.load(std::memory_order_relaxed);
  return snapshot;
}

std::vector<double> Histogram::LatencyBuckets() {
  return {0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};
}

std::vector<double> Histogram::ShortBuckets() {
  return {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1, 2.5};
}

namespace {

// A label value as the text format quotes it: backslash, double quote and newline escaped.
void AppendEscaped(std::string_view value, std::string* out) {
  for (char c : value) {
    if (c == '\\' || c == '"') {
      out->push_back('\\');
      out->push_back(c);
    } else if (c == '\n') {
      out->append("\\n");
    } else {
      out->push_back(c);
    }
  }
}

std::string Number(double value) {
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  if (std::isnan(value)) return "NaN";
  // The shortest of 15 or 17 digits that reads back as the value ("0.005", not 0.0050000...1).
  char text[32];
  std::snprintf(text, sizeof(text), "%.15g", value);
  if (std::strtod(text, nullptr) != value) std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

}  // namespace

void TextWriter::Family(std::string_view name, std::string_view type, std::string_view help) {
  text_.append("# HELP ").append(name).append(" ");
  for (char c : help) {
    if (c == '\\') {
      text_.append("\\\\");
    } else if (c == '\n') {
      text_.append("\\n");
    } else {
      text_.push_back(c);
    }
  }
  text_.append("\n# TYPE ").append(name).append(" ").append(type).append("\n");
}

void TextWriter::Name(std::string_view name, const Labels& labels, std::string_view extra_name,
                      std::string_view extra_value) {
  text_.append(name);
  if (labels.empty() && extra_name.empty()) return;
  text_.push_back('{');
  bool first = true;
  for (const auto& [label, value] : labels) {
    if (!first) text_.push_back(',');
    first = false;
    text_.append(label).append("=\"");
    AppendEscaped(value, &text_);
    text_.push_back('"');
  }
  if (!extra_name.empty()) {
    if (!first) text_.push_back(',');
    text_.append(extra_name).append("=\"").append(extra_value).push_back('"');
  }
  text_.push_back('}');
}

void TextWriter::Sample(std::string_view name, const Labels& labels, double value) {
  Name(name, labels);
  text_.append(" ").append(Number(value)).append("\n");
}

void TextWriter::Sample(std::string_view name, const Labels& labels, std::uint64_t value) {
  Name(name, labels);
  text_.append(" ").append(std::to_string(value)).append("\n");
}

void TextWriter::HistogramSamples(std::string_view name, const Labels& labels,
                                  const Histogram& histogram) {
  const Histogram::Snapshot snapshot = histogram.Read();
  const std::string bucket = std::string(name) + "_bucket";
  for (std::size_t i = 0; i < snapshot.cumulative.size(); ++i) {
    const std::string bound =
        i < snapshot.upper_bounds.size() ? Number(snapshot.upper_bounds[i]) : "+Inf";
    Name(bucket, labels, "le", bound);
    text_.append(" ").append(std::to_string(snapshot.cumulative[i])).append("\n");
  }
  Sample(std::string(name) + "_sum", labels, snapshot.sum);
  Sample(std::string(name) + "_count", labels, snapshot.cumulative.back());
}

}  // namespace vantage::server::metrics
