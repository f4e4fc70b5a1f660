// The server's YAML config file: any text gives options that pass their checks, or an error.
#include <cstdint>
#include <string>

#include "server_options.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vantage::server::ServerOptions options;
  const vantage::Status parsed = vantage::server::ParseServerOptionsYaml(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", &options);
  if (parsed.ok() && !vantage::server::ValidateServerOptions(options).ok()) __builtin_trap();
  return 0;
}
