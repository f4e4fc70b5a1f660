// The one place where core status codes become gRPC status codes.
#pragma once

#include <grpcpp/support/status.h>

#include "vantage/status.h"

namespace vantage::server {

grpc::Status ToGrpcStatus(const Status& status);

}  // namespace vantage::server
