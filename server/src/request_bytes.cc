#include "request_bytes.h"

#include <google/protobuf/stubs/logging.h>
#include <grpcpp/impl/codegen/proto_utils.h>
#include <grpcpp/support/proto_buffer_reader.h>
#include <grpcpp/support/proto_buffer_writer.h>
#include <spdlog/spdlog.h>

#include <mutex>
#include <string>

namespace vantage::server {
namespace {

// Where protobuf's log lines go while this thread parses a request: they explain its failure.
thread_local std::string* parse_reason = nullptr;

void ProtobufLog(google::protobuf::LogLevel level, const char* file, int line,
                 const std::string& message) {
  if (parse_reason != nullptr) {
    if (!parse_reason->empty()) parse_reason->append("; ");
    parse_reason->append(message);
    return;
  }
  const spdlog::level::level_enum spd =
      level == google::protobuf::LOGLEVEL_INFO      ? spdlog::level::info
      : level == google::protobuf::LOGLEVEL_WARNING ? spdlog::level::warn
                                                    : spdlog::level::err;
  spdlog::log(spd, "protobuf {}:{}: {}", file, line, message);
}

// Protobuf ends its sentences with a space and sometimes a newline.
std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\n')) text.pop_back();
  return text;
}

}  // namespace

Status ParseRequest(const grpc::ByteBuffer& bytes, google::protobuf::Message* message) {
  message->Clear();
  grpc::ByteBuffer buffer(bytes);  // shares the slices; the reader consumes this copy
  std::string reason;
  parse_reason = &reason;
  grpc::Status parsed =
      grpc::GenericDeserialize<grpc::ProtoBufferReader, google::protobuf::Message>(&buffer,
                                                                                   message);
  parse_reason = nullptr;
  if (parsed.ok()) return Status::Ok();
  message->Clear();
  reason = Trimmed(reason);
  return Status::InvalidArgument("the request does not parse as " + message->GetTypeName() +
                                 (reason.empty() ? std::string() : ": " + reason));
}

Status SerializeAnswer(const google::protobuf::Message& message, grpc::ByteBuffer* bytes) {
  bytes->Clear();  // the writer needs an empty buffer (a stream reuses its own)
  bool own_buffer = false;
  const grpc::Status serialized =
      grpc::GenericSerialize<grpc::ProtoBufferWriter, google::protobuf::Message>(message, bytes,
                                                                                 &own_buffer);
  if (!serialized.ok()) {
    return Status::Internal("the answer (" + message.GetTypeName() +
                            ") could not be serialized: " + serialized.error_message());
  }
  return Status::Ok();
}

void RouteProtobufLogs() {
  static std::once_flag routed;
  std::call_once(routed, [] { google::protobuf::SetLogHandler(&ProtobufLog); });
}

}  // namespace vantage::server
