#include "vantage_client.h"

#include <chrono>
#include <cstdio>
#include <fstream>

#include "vantage/wire/credentials.h"
#include "vantage/wire/session_id.h"

namespace vantage::ros_bridge {

std::unique_ptr<VantageClient> VantageClient::Make(const ClientOptions& options,
                                                   std::string* error) {
  StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      wire::ChannelCredentialsFor({options.tls_ca, options.tls_cert, options.tls_key});
  if (!credentials.ok()) {
    *error = credentials.status().message();
    return nullptr;
  }
  return std::unique_ptr<VantageClient>(new VantageClient(options, *credentials));
}

VantageClient::VantageClient(const ClientOptions& options,
                             std::shared_ptr<grpc::ChannelCredentials> credentials)
    : options_(options) {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(-1);
  arguments.SetMaxSendMessageSize(64 * 1024 * 1024);
  channel_ = grpc::CreateCustomChannel(options_.address, credentials, arguments);
  stub_ = v1::ViewPlanner::NewStub(channel_);
}

VantageClient::~VantageClient() {
  const std::string session = session_id();
  if (session.empty()) return;
  // Best effort and brief: a bridge that stops leaves no session behind on a live server.
  grpc::ClientContext context;
  Prepare(&context, session);
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
  v1::DeleteSessionRequest request;
  request.set_session_id(session);
  v1::DeleteSessionResponse response;
  (void)stub_->DeleteSession(&context, request, &response);
}

void VantageClient::Prepare(grpc::ClientContext* context, const std::string& session) const {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(std::int64_t(options_.timeout_s * 1000)));
  if (!session.empty()) context->AddMetadata(wire::kSessionIdMetadata, session);
  if (!options_.token.empty()) {
    context->AddMetadata(wire::kAuthorizationKey, wire::BearerValue(options_.token));
  }
}

namespace {

const char* GrpcCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "INTERNAL";
  }
}

}  // namespace

CallResult VantageClient::Result(const grpc::Status& status, const char* call) const {
  if (status.ok()) return {};
  // "PlanViews at vantage-server 127.0.0.1:50051: UNAVAILABLE: failed to connect ...".
  return {false, std::string(call) + " at vantage-server " + options_.address + ": " +
                     GrpcCodeName(status.error_code()) + ": " + status.error_message()};
}

CallResult VantageClient::CreateSession(const v1::SessionConfig& config) {
  v1::CreateSessionRequest request;
  *request.mutable_config() = config;
  request.set_session_id(wire::NewSessionId());
  grpc::ClientContext context;
  Prepare(&context, request.session_id());
  v1::Session session;
  const CallResult result =
      Result(stub_->CreateSession(&context, request, &session), "CreateSession");
  if (!result.ok) return result;  // the old session, if any, stays
  std::string old;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    old = session_id_;
    session_id_ = session.session_id();
    next_sequence_ = 1;
  }
  if (!old.empty()) {
    grpc::ClientContext delete_context;
    Prepare(&delete_context, old);
    v1::DeleteSessionRequest remove;
    remove.set_session_id(old);
    v1::DeleteSessionResponse removed;
    (void)stub_->DeleteSession(&delete_context, remove, &removed);  // gone already is fine
  }
  return result;
}

CallResult VantageClient::SessionResult(const grpc::Status& status, const char* call,
                                        const std::string& session) {
  CallResult result = Result(status, call);
  if (status.error_code() == grpc::StatusCode::NOT_FOUND && !session.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (session_id_ == session) session_id_.clear();
    result.session_lost = true;
  }
  return result;
}

bool VantageClient::has_session() const { return !session_id().empty(); }

std::string VantageClient::session_id() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return session_id_;
}

CallResult VantageClient::Integrate(v1::IntegrateScanRequest request,
                                    v1::IntegrateScanResponse* response) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    request.set_session_id(session_id_);
    request.set_sequence(next_sequence_++);
  }
  grpc::ClientContext context;
  Prepare(&context, request.session_id());
  return SessionResult(stub_->IntegrateScan(&context, request, response), "IntegrateScan",
                       request.session_id());
}

CallResult VantageClient::Plan(v1::PlanViewsRequest request, v1::PlanViewsResponse* response) {
  request.set_session_id(session_id());
  grpc::ClientContext context;
  Prepare(&context, request.session_id());
  return SessionResult(stub_->PlanViews(&context, request, response), "PlanViews",
                       request.session_id());
}

CallResult VantageClient::Evaluate(v1::EvaluateViewsRequest request,
                                   v1::EvaluateViewsResponse* response) {
  request.set_session_id(session_id());
  grpc::ClientContext context;
  Prepare(&context, request.session_id());
  return SessionResult(stub_->EvaluateViews(&context, request, response), "EvaluateViews",
                       request.session_id());
}

CallResult VantageClient::Voxels(v1::GetVoxelsRequest request,
                                 std::vector<v1::VoxelBatch>* batches) {
  request.set_session_id(session_id());
  grpc::ClientContext context;
  Prepare(&context, request.session_id());
  auto reader = stub_->GetVoxels(&context, request);
  batches->clear();
  v1::VoxelBatch batch;
  while (reader->Read(&batch)) batches->push_back(std::move(batch));
  return SessionResult(reader->Finish(), "GetVoxels", request.session_id());
}

CallResult VantageClient::Session(v1::Session* session) {
  v1::GetSessionRequest request;
  request.set_session_id(session_id());
  grpc::ClientContext context;
  Prepare(&context, request.session_id());
  return SessionResult(stub_->GetSession(&context, request, session), "GetSession",
                       request.session_id());
}

CallResult VantageClient::Export(const std::string& path) {
  v1::ExportModelRequest request;
  request.set_session_id(session_id());
  const bool full = path.size() > 3 && path.compare(path.size() - 3, 3, ".ot") == 0;
  request.set_format(full ? v1::MODEL_FORMAT_OT : v1::MODEL_FORMAT_BT);
  grpc::ClientContext context;
  Prepare(&context, request.session_id());
  auto reader = stub_->ExportModel(&context, request);
  std::string data;
  v1::ModelChunk chunk;
  while (reader->Read(&chunk)) data += chunk.data();
  const CallResult result = SessionResult(reader->Finish(), "ExportModel", request.session_id());
  if (!result.ok) return result;
  const std::string temporary = path + ".part";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    if (!file || !file.write(data.data(), std::streamsize(data.size())) || !file.flush()) {
      std::remove(temporary.c_str());
      return {false, "cannot write " + path};
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    return {false, "cannot write " + path};
  }
  return {};
}

}  // namespace vantage::ros_bridge
