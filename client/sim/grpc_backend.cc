#include <grpcpp/grpcpp.h>

#include <fstream>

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
    grpc::ClientContext context;
    Tag(&context);
    v1::Session session;
    const Status created =
        wire::FromGrpcStatus(stub_->CreateSession(&context, request, &session), "CreateSession");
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
    grpc::ClientContext context;
    Tag(&context);
    v1::GetSessionRequest request;
    request.set_session_id(session_id);
    v1::Session session;
    const Status found =
        wire::FromGrpcStatus(stub_->GetSession(&context, request, &session), "GetSession");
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
    grpc::ClientContext context;
    Tag(&context);
    v1::IntegrateScanResponse response;
    VANTAGE_RETURN_IF_ERROR(
        wire::FromGrpcStatus(stub_->IntegrateScan(&context, request, &response), "IntegrateScan"));
    IntegrationStats stats;
    wire::FromProto(response, &stats);
    return stats;
  }

  StatusOr<PlannedViews> Plan(const PlanRequest& plan_request,
                              const StopCriteria& criteria) override {
    v1::PlanViewsRequest request;
    wire::ToProto(plan_request, criteria, &request);
    request.set_session_id(session_id_);
    grpc::ClientContext context;
    Tag(&context);
    v1::PlanViewsResponse response;
    VANTAGE_RETURN_IF_ERROR(
        wire::FromGrpcStatus(stub_->PlanViews(&context, request, &response), "PlanViews"));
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
