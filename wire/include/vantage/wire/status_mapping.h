// The one place where core status codes and gRPC status codes are mapped, both ways.
#pragma once

#include <google/protobuf/descriptor.h>
#include <grpcpp/support/status.h>

#include <cstddef>
#include <string>
#include <string_view>

#include "vantage/status.h"

namespace vantage::wire {

// The status's message is cut to kMaxStatusMessage bytes: an answer's metadata stays small
// whatever a request held.
inline constexpr std::size_t kMaxStatusMessage = 1024;
// INVALID_ARGUMENT and RESOURCE_EXHAUSTED carry their google.rpc details (error_details.h) for a
// request of type `request` (null: no field path is looked for).
grpc::StatusCode ToGrpcCode(StatusCode code);
grpc::Status ToGrpcStatus(const Status& status,
                          const google::protobuf::Descriptor* request = nullptr);
// For clients: a call's gRPC status as a core status, its message prefixed with `what`.
Status FromGrpcStatus(const grpc::Status& status, const std::string& what);

// Text from a request as messages and logs may quote it: at most `max` bytes (then "... (N
// bytes)"), bytes that are not printable ASCII as '?'.
std::string Bounded(std::string_view text, std::size_t max = 40);

}  // namespace vantage::wire
