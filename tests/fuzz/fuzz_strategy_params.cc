// Strategy parameters as a client sends them: the first line names a metric or a synthesis
// method (a name that is not registered is tried as both), each further line is `key=value`.
// Whatever the text, the strategy is made or refused with an error; never a crash.
#include <cstdint>
#include <sstream>
#include <string>

#include "vantage/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream text(std::string(reinterpret_cast<const char*>(data), size));
  std::string name, line;
  std::getline(text, name);
  vantage::ParamMap params;
  while (std::getline(text, line)) {
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos) {
      params[line];
    } else {
      params[line.substr(0, equals)] = line.substr(equals + 1);
    }
  }
  (void)vantage::MakeMetric(name, params);
  (void)vantage::MakeSynthesisMethod(name, params);
  return 0;
}
