#include "vantage/wire/status_mapping.h"

#include "vantage/wire/error_details.h"

namespace vantage::wire {

grpc::Status ToGrpcStatus(const Status& status, const google::protobuf::Descriptor* request) {
  grpc::StatusCode code = grpc::StatusCode::UNKNOWN;
  switch (status.code()) {
    case StatusCode::kOk:
      return grpc::Status::OK;
    case StatusCode::kInvalidArgument:
      code = grpc::StatusCode::INVALID_ARGUMENT;
      break;
    case StatusCode::kNotFound:
      code = grpc::StatusCode::NOT_FOUND;
      break;
    case StatusCode::kFailedPrecondition:
      code = grpc::StatusCode::FAILED_PRECONDITION;
      break;
    case StatusCode::kAlreadyExists:
      code = grpc::StatusCode::ALREADY_EXISTS;
      break;
    case StatusCode::kResourceExhausted:
      code = grpc::StatusCode::RESOURCE_EXHAUSTED;
      break;
    case StatusCode::kCancelled:
      code = grpc::StatusCode::CANCELLED;
      break;
    case StatusCode::kDeadlineExceeded:
      code = grpc::StatusCode::DEADLINE_EXCEEDED;
      break;
    case StatusCode::kInternal:
      code = grpc::StatusCode::INTERNAL;
      break;
    case StatusCode::kUnauthenticated:
      code = grpc::StatusCode::UNAUTHENTICATED;
      break;
  }
  std::string message = status.message().size() <= kMaxStatusMessage
                            ? status.message()
                            : Bounded(status.message(), kMaxStatusMessage - 32);
  if (code != grpc::StatusCode::INVALID_ARGUMENT && code != grpc::StatusCode::RESOURCE_EXHAUSTED) {
    return grpc::Status(code, std::move(message));
  }
  google::rpc::Status details = DetailsOf(status, message, request);
  details.set_code(int(code));
  return grpc::Status(code, std::move(message), details.SerializeAsString());
}

Status FromGrpcStatus(const grpc::Status& status, const std::string& what) {
  if (status.ok()) return Status::Ok();
  std::string message = what + ": " + status.error_message();
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
      return Status::InvalidArgument(std::move(message));
    case grpc::StatusCode::NOT_FOUND:
      return Status::NotFound(std::move(message));
    case grpc::StatusCode::FAILED_PRECONDITION:
      return Status::FailedPrecondition(std::move(message));
    case grpc::StatusCode::ALREADY_EXISTS:
      return Status::AlreadyExists(std::move(message));
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return Status::ResourceExhausted(std::move(message));
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return Status::DeadlineExceeded(std::move(message));
    case grpc::StatusCode::CANCELLED:
      return Status::Cancelled(std::move(message));
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return Status::Unauthenticated(std::move(message));
    default:
      return Status::Internal(std::move(message));
  }
}

std::string Bounded(std::string_view text, std::size_t max) {
  std::string bounded(text.substr(0, max));
  for (char& c : bounded) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  if (text.size() > max) bounded += "... (" + std::to_string(text.size()) + " bytes)";
  return bounded;
}

}  // namespace vantage::wire
