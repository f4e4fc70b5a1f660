#include "vantage/wire/session_id.h"

#include <cstdint>
#include <cstdio>
#include <random>

namespace vantage::wire {

std::string NewSessionId() {
  std::random_device device;  // the kernel's CSPRNG on Linux
  char text[33];
  std::uint32_t words[4];
  for (std::uint32_t& word : words) word = device();
  std::snprintf(text, sizeof(text), "%08x%08x%08x%08x", words[0], words[1], words[2], words[3]);
  return text;
}

bool IsSessionId(const std::string& text) {
  return text.size() == 32 && text.find_first_not_of("0123456789abcdef") == std::string::npos;
}

}  // namespace vantage::wire
