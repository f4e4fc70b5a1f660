// The registry of strategies: every synthesis method and metric by name, with its parameters.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vantage/metric.h"
#include "vantage/parameters.h"
#include "vantage/synthesis.h"

namespace vantage {

template <typename Strategy>
struct StrategyInfo {
  std::string name;
  std::string description;
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Strategy>(const ParamValues&)> create;
};

using MetricInfo = StrategyInfo<Metric>;
using SynthesisInfo = StrategyInfo<SynthesisMethod>;

// Every registered strategy, in name order.
const std::vector<MetricInfo>& RegisteredMetrics();
const std::vector<SynthesisInfo>& RegisteredSynthesisMethods();

// A strategy by name with strictly parsed parameters. Unknown names are invalid_argument
// listing the available ones; bad parameters name the key and what is allowed.
StatusOr<std::unique_ptr<Metric>> MakeMetric(const std::string& name, const ParamMap& params);
StatusOr<std::unique_ptr<SynthesisMethod>> MakeSynthesisMethod(const std::string& name,
                                                               const ParamMap& params);

}  // namespace vantage
