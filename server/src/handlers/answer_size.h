// Answers that must fit the server's message cap: the largest encoding of one repeated element,
// so that a request whose answer cannot fit is refused before any work.
#pragma once

#include <google/protobuf/message.h>

#include <cstddef>
#include <string>

#include "vantage/status.h"

namespace vantage::server::handlers {

// The largest encoded size of `prototype`'s type as an element of a repeated field: every
// singular number at its widest varint or fixed size, every sub-message likewise (strings, bytes
// and repeated fields empty), plus the element's tag and length.
std::size_t MaxElementBytes(const google::protobuf::Message& prototype);

// resource_exhausted naming `field` when `count` elements of `element_bytes` (and `fixed` bytes
// more) would not fit in `max_message_bytes`; it says how many would.
Status CheckAnswerFits(const std::string& field, std::size_t count, std::size_t element_bytes,
                       std::size_t fixed, std::size_t max_message_bytes);

}  // namespace vantage::server::handlers
