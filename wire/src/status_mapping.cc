#include "vantage/wire/status_mapping.h"

#include "vantage/wire/error_details.h"

namespace vantage::wire {

grpc::StatusCode ToGrpcCode(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return grpc::StatusCode::OK;
    case StatusCode::kInvalidArgument:
      return grpc::StatusCode::INVALID_ARGUMENT;
    case StatusCode::kNotFound:
      return grpc::StatusCode::NOT_FOUND;
    case StatusCode::kFailedPrecondition:
      return grpc::StatusCode::FAILED_PRECONDITION;
    case StatusCode::kAlreadyExists:
      return grpc::StatusCode::ALREADY_EXISTS;
    case StatusCode::kResourceExhausted:
      return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case StatusCode::kCancelled:
      return grpc::StatusCode::CANCELLED;
    case StatusCode::kDeadlineExceeded:
      return grpc::StatusCode::DEADLINE_EXCEEDED;
    case StatusCode::kInternal:
      return grpc::StatusCode::INTERNAL;
    case StatusCode::kUnauthenticated:
      return grpc::StatusCode::UNAUTHENTICATED;
  }
  return grpc::StatusCode::UNKNOWN;
}

grpc::Status ToGrpcStatus(const Status& status, const google::protobuf::Descriptor* request) {
  if (status.ok()) return grpc::Status::OK;
  const grpc::StatusCode code = ToGrpcCode(status.code());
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
