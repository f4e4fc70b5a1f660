// Requests arrive as bytes and are parsed by the call wrapper (call.h), not by gRPC: a request that
// does not parse is then answered INVALID_ARGUMENT with its message type and protobuf's reason,
// logged and counted, where gRPC's own parsing would answer UNIMPLEMENTED with an empty message.
#pragma once

#include <google/protobuf/message.h>
#include <grpcpp/support/byte_buffer.h>

#include "vantage/status.h"

namespace vantage::server {

// Parses `bytes` into `message` (cleared first); protobuf's reason reaches the status once
// RouteProtobufLogs has run (the service runs it when it is made). INVALID_ARGUMENT naming the
// message type, with protobuf's reason where it gives one (a string field's invalid UTF-8 names the
// field).
Status ParseRequest(const grpc::ByteBuffer& bytes, google::protobuf::Message* message);

// Serializes an answer into `bytes` (its old contents dropped).
Status SerializeAnswer(const google::protobuf::Message& message, grpc::ByteBuffer* bytes);

// Routes protobuf's own log lines into the server's log (spdlog), so that the log holds only the
// server's lines; idempotent.
void RouteProtobufLogs();

}  // namespace vantage::server
