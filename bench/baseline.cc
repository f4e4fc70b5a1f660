#include "baseline.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

namespace vantage::bench {

bool WriteBaseline(const std::string& path, const Figures& figures, const std::string& machine) {
  nlohmann::json json;
  json["machine"] = machine;
  json["unit"] = "ms";
  json["figures"] = figures;
  std::ofstream out(path);
  out << json.dump(2) << "\n";
  if (!out) {
    std::fprintf(stderr, "vantage-bench: cannot write the baseline %s\n", path.c_str());
    return false;
  }
  std::printf("baseline written to %s: %zu figures\n", path.c_str(), figures.size());
  return true;
}

void CompareWithBaseline(const std::string& path, const Figures& figures, double worse_by) {
  std::ifstream in(path);
  if (!in) {
    std::printf("baseline %s: none (--write-baseline=%s makes one)\n", path.c_str(), path.c_str());
    return;
  }
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded() || !json.contains("figures") || !json["figures"].is_object()) {
    std::printf("baseline %s: not a baseline file\n", path.c_str());
    return;
  }
  std::size_t compared = 0;
  std::vector<std::string> worse;
  for (const auto& [name, value] : figures) {
    const auto found = json["figures"].find(name);
    if (found == json["figures"].end() || !found->is_number()) continue;
    const double before = found->get<double>();
    if (!(before > 0)) continue;
    ++compared;
    const double change = value / before - 1;
    if (change > worse_by) {
      char line[256];
      std::snprintf(line, sizeof(line), "  %-60s %10.2f ms, baseline %10.2f ms (%+.0f %%)",
                    name.c_str(), value, before, 100 * change);
      worse.push_back(line);
    }
  }
  std::printf("\nbaseline %s (%s): %zu figures compared, %zu more than %.0f %% worse\n",
              path.c_str(), json.value("machine", std::string("?")).c_str(), compared, worse.size(),
              100 * worse_by);
  for (const std::string& line : worse) std::printf("%s\n", line.c_str());
}

}  // namespace vantage::bench
