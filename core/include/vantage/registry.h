// The registry of strategies: every synthesis method and metric by name, with its parameters.
// The built-in ones are the files of core/src/metrics/ and core/src/synthesis/ (the build lists
// them); library users add their own with RegisterMetric / RegisterSynthesisMethod.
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
  std::string name;  // lower case, digits and '_'
  std::string description;
  std::vector<ParamSpec> params;
  // Called with the parsed parameters (every declared one has a value).
  std::function<std::unique_ptr<Strategy>(const ParamValues&)> create;
};

using MetricInfo = StrategyInfo<Metric>;
using SynthesisInfo = StrategyInfo<SynthesisMethod>;

// Every registered strategy, in name order (a copy: registration may go on meanwhile).
std::vector<MetricInfo> RegisteredMetrics();
std::vector<SynthesisInfo> RegisteredSynthesisMethods();

// Adds a strategy, from then on made by name like the built-in ones (planning, ListMethods, the
// comparison). invalid_argument for a name that is empty, malformed or taken (the message lists
// the registered ones), a missing factory, or parameters whose defaults do not parse; the registry
// is unchanged then. Thread-safe.
Status RegisterMetric(MetricInfo info);
Status RegisterSynthesisMethod(SynthesisInfo info);

// A strategy by name with strictly parsed parameters. Unknown names are invalid_argument
// listing the available ones; bad parameters name the key and what is allowed.
StatusOr<std::unique_ptr<Metric>> MakeMetric(const std::string& name, const ParamMap& params);
StatusOr<std::unique_ptr<SynthesisMethod>> MakeSynthesisMethod(const std::string& name,
                                                               const ParamMap& params);

}  // namespace vantage
