// The one place where core status codes and gRPC status codes are mapped, both ways.
#pragma once

#include <grpcpp/support/status.h>

#include <string>

#include "vantage/status.h"

namespace vantage::wire {

grpc::Status ToGrpcStatus(const Status& status);
// For clients: a call's gRPC status as a core status, its message prefixed with `what`.
Status FromGrpcStatus(const grpc::Status& status, const std::string& what);

}  // namespace vantage::wire
