// Session ids: 128 random bits as 32 lower-case hex digits. Clients may draw them (so that a proxy
// routing by the x-session-id metadata finds the replica that holds a session), servers check them.
#pragma once

#include <string>

namespace vantage::wire {

// 128 random bits from the operating system, as 32 lower-case hex digits.
std::string NewSessionId();
bool IsSessionId(const std::string& text);

// The metadata key that carries a call's session id, for proxies.
inline constexpr const char* kSessionIdMetadata = "x-session-id";

}  // namespace vantage::wire
