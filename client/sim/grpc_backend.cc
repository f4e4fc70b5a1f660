#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

#include "backend.h"
#include "vantage/v1/planner.grpc.pb.h"
#include "vantage/wire/conversions.h"
#include "vantage/wire/session_id.h"
#include "vantage/wire/status_mapping.h"

namespace vantage::sim_client {
namespace {

namespace v1 = ::vantage::v1;

class GrpcBackend final : public Backend {
 public:
  GrpcBackend(std::string address, std::shared_ptr<grpc::ChannelCredentials> credentials,
              std::string token)
      : address_(std::move(address)), token_(std::move(token)) {
    grpc::ChannelArguments arguments;
    arguments.SetMaxReceiveMessageSize(-1);
    arguments.SetMaxSendMessageSize(64 * 1024 * 1024);
    // UNAVAILABLE (a replica restarting, a proxy between upstreams) is tried again with backoff;
    // scans carry sequence numbers, so one resent counts once.
    arguments.SetInt(GRPC_ARG_ENABLE_RETRIES, 1);
    arguments.SetServiceConfigJSON(R"({"methodConfig": [{
        "name": [{"service": "vantage.v1.ViewPlanner"}],
        "retryPolicy": {"maxAttempts": 5, "initialBackoff": "0.5s", "maxBackoff": "4s",
                        "backoffMultiplier": 2, "retryableStatusCodes": ["UNAVAILABLE"]}}]})");
    channel_ = grpc::CreateCustomChannel(address_, credentials, arguments);
    stub_ = v1::ViewPlanner::NewStub(channel_);
  }
  ~GrpcBackend() override {
    if (!keep_) Close();
  }
  void Keep() override { keep_ = true; }

  Status CreateSession(const SessionConfig& config) override {
    if (!channel_->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
      return Status::NotFound("cannot reach vantage-server at " + address_);
    }
    v1::CreateSessionRequest request;
    wire::ToProto(config, request.mutable_config());
    // The client draws the id, so that a proxy routing by x-session-id sends this call to the
    // replica that will hold the session.
    session_id_ = wire::NewSessionId();
    request.set_session_id(session_id_);
    v1::Session session;
    int attempts = 0;
    grpc::Status status = Retrying([&](grpc::ClientContext* context) {
      ++attempts;
      return stub_->CreateSession(context, request, &session);
    });
    // A retry of a creation whose answer was lost finds its own session.
    if (attempts > 1 && status.error_code() == grpc::StatusCode::ALREADY_EXISTS) {
      status = grpc::Status::OK;
    }
    const Status created = wire::FromGrpcStatus(status, "CreateSession");
    if (!created.ok()) session_id_.clear();
    next_sequence_ = 1;
    return created;
  }

  Status ImportSession(const SessionConfig& config, const std::string& file_data,
                       ModelFormat format) override {
    if (!channel_->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
      return Status::NotFound("cannot reach vantage-server at " + address_);
    }
    session_id_ = wire::NewSessionId();
    grpc::ClientContext context;
    Tag(&context);
    v1::Session session;
    auto writer = stub_->ImportModel(&context, &session);
    constexpr std::size_t kChunk = 1 << 20;
    for (std::size_t offset = 0; offset == 0 || offset < file_data.size(); offset += kChunk) {
      v1::ImportModelChunk chunk;
      if (offset == 0) {
        wire::ToProto(config, chunk.mutable_config());
        chunk.set_session_id(session_id_);
        chunk.set_format(format == ModelFormat::kFull ? v1::MODEL_FORMAT_OT : v1::MODEL_FORMAT_BT);
      }
      chunk.set_data(file_data.substr(offset, kChunk));
      if (!writer->Write(chunk)) break;
    }
    writer->WritesDone();
    const Status imported = wire::FromGrpcStatus(writer->Finish(), "ImportModel");
    if (!imported.ok()) session_id_.clear();
    next_sequence_ = 1;
    return imported;
  }

  Status AttachSession(const std::string& session_id) override {
    if (!channel_->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
      return Status::NotFound("cannot reach vantage-server at " + address_);
    }
    session_id_ = session_id;
    v1::GetSessionRequest request;
    request.set_session_id(session_id);
    v1::Session session;
    const Status found =
        wire::FromGrpcStatus(Retrying([&](grpc::ClientContext* context) {
                               return stub_->GetSession(context, request, &session);
                             }),
                             "GetSession");
    if (!found.ok()) {
      session_id_.clear();
      return found;
    }
    next_sequence_ = session.last_sequence() + 1;
    return Status::Ok();
  }

  StatusOr<IntegrationStats> Integrate(const Scan& scan) override {
    v1::IntegrateScanRequest request;
    wire::ToProto(scan, &request);
    request.set_session_id(session_id_);
    request.set_sequence(next_sequence_);  // a scan resent after a lost answer counts once
    v1::IntegrateScanResponse response;
    VANTAGE_RETURN_IF_ERROR(wire::FromGrpcStatus(Retrying([&](grpc::ClientContext* context) {
                                                   return stub_->IntegrateScan(context, request,
                                                                               &response);
                                                 }),
                                                 "IntegrateScan"));
    ++next_sequence_;
    IntegrationStats stats;
    wire::FromProto(response, &stats);
    return stats;
  }

  StatusOr<PlannedViews> Plan(const PlanRequest& plan_request,
                              const StopCriteria& criteria) override {
    v1::PlanViewsRequest request;
    wire::ToProto(plan_request, criteria, &request);
    request.set_session_id(session_id_);
    v1::PlanViewsResponse response;
    VANTAGE_RETURN_IF_ERROR(wire::FromGrpcStatus(Retrying([&](grpc::ClientContext* context) {
                                                   return stub_->PlanViews(context, request,
                                                                           &response);
                                                 }),
                                                 "PlanViews"));
    PlannedViews planned;
    VANTAGE_RETURN_IF_ERROR(wire::FromProto(response, &planned));
    return planned;
  }

  StatusOr<std::vector<Vec3>> OccupiedCentres() override {
    v1::GetVoxelsRequest request;
    request.set_session_id(session_id_);
    request.add_classes(v1::VOXEL_CLASS_OCCUPIED);
    grpc::ClientContext context;
    Tag(&context);
    auto reader = stub_->GetVoxels(&context, request);
    std::vector<Vec3> centres;
    v1::VoxelBatch batch;
    while (reader->Read(&batch)) {
      std::vector<Vec3> part;
      VANTAGE_RETURN_IF_ERROR(
          wire::PointsFromBytes(batch.centers(), "centers", std::size_t(1) << 30, &part));
      centres.insert(centres.end(), part.begin(), part.end());
    }
    VANTAGE_RETURN_IF_ERROR(wire::FromGrpcStatus(reader->Finish(), "GetVoxels"));
    return centres;
  }

  Status ExportModel(const std::string& path) override {
    v1::ExportModelRequest request;
    request.set_session_id(session_id_);
    request.set_format(v1::MODEL_FORMAT_BT);
    grpc::ClientContext context;
    Tag(&context);
    auto reader = stub_->ExportModel(&context, request);
    std::ofstream file(path, std::ios::binary);
    if (!file) return Status::InvalidArgument("cannot write " + path);
    v1::ModelChunk chunk;
    while (reader->Read(&chunk)) file << chunk.data();
    return wire::FromGrpcStatus(reader->Finish(), "ExportModel");
  }

  std::string SessionId() const override { return session_id_; }

  void Close() override {
    if (session_id_.empty()) return;
    v1::DeleteSessionRequest request;
    request.set_session_id(session_id_);
    grpc::ClientContext context;
    Tag(&context);
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    v1::DeleteSessionResponse response;
    (void)stub_->DeleteSession(&context, request, &response);
    session_id_.clear();
  }

 private:
  // UNAVAILABLE that outlasts the channel's own retries is tried again here, with backoff, for up
  // to 30 s: a replica restarting behind nginx is answered meanwhile with an HTTP 502, which gRPC
  // takes as UNAVAILABLE but does not retry. Scans carry their sequence number, so one that did
  // arrive counts once.
  template <typename Attempt>
  grpc::Status Retrying(const Attempt& attempt) const {
    auto delay = std::chrono::milliseconds(250);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (;;) {
      grpc::ClientContext context;
      Tag(&context);
      const grpc::Status status = attempt(&context);
      if (status.error_code() != grpc::StatusCode::UNAVAILABLE ||
          std::chrono::steady_clock::now() + delay > give_up) {
        return status;
      }
      std::this_thread::sleep_for(delay);
      delay = std::min(delay * 2, std::chrono::milliseconds(2000));
    }
  }

  // Sessions live in one replica: the id lets a proxy route every call of a session there.
  void Tag(grpc::ClientContext* context) const {
    context->AddMetadata(wire::kSessionIdMetadata, session_id_);
    if (!token_.empty()) context->AddMetadata(wire::kAuthorizationKey, wire::BearerValue(token_));
  }

  std::string address_;
  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
  std::string session_id_;
  std::uint64_t next_sequence_ = 1;  // of the next scan
  bool keep_ = false;                // the session outlives the backend
};

}  // namespace

std::unique_ptr<Backend> MakeGrpcBackend(const std::string& address) {
  return std::make_unique<GrpcBackend>(address, grpc::InsecureChannelCredentials(), "");
}

StatusOr<std::unique_ptr<Backend>> MakeGrpcBackend(const std::string& address,
                                                   const ClientSecurity& security) {
  StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      wire::ChannelCredentialsFor(security.tls);
  if (!credentials.ok()) return credentials.status();
  return std::unique_ptr<Backend>(
      std::make_unique<GrpcBackend>(address, *credentials, security.token));
}

}  // namespace vantage::sim_client
