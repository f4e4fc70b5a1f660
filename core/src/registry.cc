#include "vantage/registry.h"

#include <algorithm>

namespace vantage {

#define VANTAGE_METRIC(Name) MetricInfo Name##Metric();
#include "metrics/metric_list.inc"
#undef VANTAGE_METRIC
#define VANTAGE_SYNTHESIS(Name) SynthesisInfo Name##Synthesis();
#include "synthesis/synthesis_list.inc"
#undef VANTAGE_SYNTHESIS

namespace {

template <typename Info>
std::vector<Info> SortedByName(std::vector<Info> infos) {
  std::sort(infos.begin(), infos.end(),
            [](const Info& a, const Info& b) { return a.name < b.name; });
  return infos;
}

template <typename Strategy>
StatusOr<std::unique_ptr<Strategy>> Make(const std::vector<StrategyInfo<Strategy>>& infos,
                                         const std::string& kind, const std::string& name,
                                         const ParamMap& params) {
  std::string available;
  for (const auto& info : infos) {
    if (info.name == name) {
      StatusOr<ParamValues> values = ParseParams(kind + " '" + name + "'", info.params, params);
      if (!values.ok()) return values.status();
      return info.create(*values);
    }
    available += (available.empty() ? "" : ", ") + info.name;
  }
  return Status::InvalidArgument("unknown " + kind + " '" + name + "'; available: " + available);
}

}  // namespace

const std::vector<MetricInfo>& RegisteredMetrics() {
  static const std::vector<MetricInfo> metrics = SortedByName(std::vector<MetricInfo>{
#define VANTAGE_METRIC(Name) Name##Metric(),
#include "metrics/metric_list.inc"
#undef VANTAGE_METRIC
  });
  return metrics;
}

const std::vector<SynthesisInfo>& RegisteredSynthesisMethods() {
  static const std::vector<SynthesisInfo> methods = SortedByName(std::vector<SynthesisInfo>{
#define VANTAGE_SYNTHESIS(Name) Name##Synthesis(),
#include "synthesis/synthesis_list.inc"
#undef VANTAGE_SYNTHESIS
  });
  return methods;
}

StatusOr<std::unique_ptr<Metric>> MakeMetric(const std::string& name, const ParamMap& params) {
  return Make(RegisteredMetrics(), "metric", name, params);
}

StatusOr<std::unique_ptr<SynthesisMethod>> MakeSynthesisMethod(const std::string& name,
                                                               const ParamMap& params) {
  return Make(RegisteredSynthesisMethods(), "synthesis method", name, params);
}

}  // namespace vantage
