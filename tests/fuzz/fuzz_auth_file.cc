// The auth file (YAML tenants): any text gives tenants or an error; tenants it gives answer
// Authenticate for a token none of them holds with UNAUTHENTICATED.
#include <cstdint>
#include <string>

#include "security/auth.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const vantage::StatusOr<vantage::server::Authenticator> auth =
      vantage::server::Authenticator::Parse(std::string(reinterpret_cast<const char*>(data), size),
                                            "auth-file fuzz.yaml");
  if (!auth.ok()) return 0;
  if (auth->size() == 0) __builtin_trap();
  if (auth->Authenticate("Bearer not-a-token-of-the-fuzzer").ok()) __builtin_trap();
  return 0;
}
