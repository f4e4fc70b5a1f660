#include "vantage/registry.h"

#include <algorithm>
#include <mutex>
#include <shared_mutex>

namespace vantage {

// Each file of core/src/metrics/<name>.cc defines `MetricInfo <Name>Metric()` (<Name> in
// CamelCase), each of core/src/synthesis/<name>.cc `SynthesisInfo <Name>Synthesis()`; the build
// generates the lists from the files (cmake/VantageStrategies.cmake).
#define VANTAGE_METRIC(Name) MetricInfo Name##Metric();
#define VANTAGE_SYNTHESIS(Name) SynthesisInfo Name##Synthesis();
#include "metric_list.inc"
#include "synthesis_list.inc"
#undef VANTAGE_METRIC
#undef VANTAGE_SYNTHESIS

namespace {

template <typename Info>
std::string Names(const std::vector<Info>& infos) {
  std::string names;
  for (const Info& info : infos) names += (names.empty() ? "" : ", ") + info.name;
  return names;
}

template <typename Info>
void SortByName(std::vector<Info>* infos) {
  std::sort(infos->begin(), infos->end(),
            [](const Info& a, const Info& b) { return a.name < b.name; });
}

// One kind of strategy: the built-in ones, then whatever users register.
template <typename Strategy>
class Registry {
 public:
  using Info = StrategyInfo<Strategy>;

  Registry(std::string kind, std::vector<Info> built_in)
      : kind_(std::move(kind)), infos_(std::move(built_in)) {
    SortByName(&infos_);
  }

  std::vector<Info> List() const {
    std::shared_lock lock(mutex_);
    return infos_;
  }

  Status Add(Info info) {
    if (info.name.empty() ||
        info.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
      return Status::InvalidArgument(kind_ + " name '" + info.name +
                                     "' must be lower-case letters, digits and '_'");
    }
    if (!info.create) {
      return Status::InvalidArgument(kind_ + " '" + info.name + "' has no factory");
    }
    StatusOr<ParamValues> defaults = ParseParams(kind_ + " '" + info.name + "'", info.params, {});
    if (!defaults.ok()) return defaults.status();
    std::unique_lock lock(mutex_);
    for (const Info& existing : infos_) {
      if (existing.name == info.name) {
        return Status::InvalidArgument(kind_ + " '" + info.name +
                                       "' is registered already; registered: " + Names(infos_));
      }
    }
    infos_.push_back(std::move(info));
    SortByName(&infos_);
    return Status::Ok();
  }

  StatusOr<std::unique_ptr<Strategy>> Make(const std::string& name, const ParamMap& params) const {
    std::function<std::unique_ptr<Strategy>(const ParamValues&)> create;
    StatusOr<ParamValues> values = Status::InvalidArgument("");
    {
      std::shared_lock lock(mutex_);
      const auto it = std::find_if(infos_.begin(), infos_.end(),
                                   [&](const Info& info) { return info.name == name; });
      if (it == infos_.end()) {
        return Status::InvalidArgument("unknown " + kind_ + " '" + name +
                                       "'; available: " + Names(infos_));
      }
      values = ParseParams(kind_ + " '" + name + "'", it->params, params);
      create = it->create;
    }
    if (!values.ok()) return values.status();
    return create(*values);
  }

 private:
  const std::string kind_;
  mutable std::shared_mutex mutex_;
  std::vector<Info> infos_;
};

Registry<Metric>& Metrics() {
  static Registry<Metric> registry("metric", {
#define VANTAGE_METRIC(Name) Name##Metric(),
#include "metric_list.inc"
#undef VANTAGE_METRIC
                                             });
  return registry;
}

Registry<SynthesisMethod>& SynthesisMethods() {
  static Registry<SynthesisMethod> registry("synthesis method", {
#define VANTAGE_SYNTHESIS(Name) Name##Synthesis(),
#include "synthesis_list.inc"
#undef VANTAGE_SYNTHESIS
                                                                });
  return registry;
}

}  // namespace

std::vector<MetricInfo> RegisteredMetrics() { return Metrics().List(); }
std::vector<SynthesisInfo> RegisteredSynthesisMethods() { return SynthesisMethods().List(); }

Status RegisterMetric(MetricInfo info) { return Metrics().Add(std::move(info)); }
Status RegisterSynthesisMethod(SynthesisInfo info) {
  return SynthesisMethods().Add(std::move(info));
}

StatusOr<std::unique_ptr<Metric>> MakeMetric(const std::string& name, const ParamMap& params) {
  return Metrics().Make(name, params);
}

StatusOr<std::unique_ptr<SynthesisMethod>> MakeSynthesisMethod(const std::string& name,
                                                               const ParamMap& params) {
  return SynthesisMethods().Make(name, params);
}

}  // namespace vantage
