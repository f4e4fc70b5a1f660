#include <grpcpp/grpcpp.h>

#include <fstream>

#include "backend.h"
#include "conversions.h"
#include "status_mapping.h"
#include "vantage/v1/planner.grpc.pb.h"

namespace vantage::sim_client {
namespace {

namespace v1 = ::vantage::v1;
using server::FromProto;
using server::ToProto;

class GrpcBackend final : public Backend {
 public:
  explicit GrpcBackend(std::string address) : address_(std::move(address)) {
    grpc::ChannelArguments arguments;
    arguments.SetMaxReceiveMessageSize(-1);
    arguments.SetMaxSendMessageSize(64 * 1024 * 1024);
    channel_ = grpc::CreateCustomChannel(address_, grpc::InsecureChannelCredentials(), arguments);
    stub_ = v1::ViewPlanner::NewStub(channel_);
  }
  ~GrpcBackend() override { Close(); }

  Status CreateSession(const SessionSpec& spec) override {
    if (!channel_->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
      return Status::NotFound("cannot reach vantage-server at " + address_);
    }
    v1::CreateSessionRequest request;
    server::SessionSettings settings{spec.model, spec.sensor, spec.robot};
    ToProto(settings, request.mutable_config());
    // The client draws the id, so that a proxy routing by x-session-id sends this call to the
    // replica that will hold the session.
    session_id_ = server::NewSessionId();
    request.set_session_id(session_id_);
    grpc::ClientContext context;
    Tag(&context);
    v1::Session session;
    const Status created =
        server::FromGrpcStatus(stub_->CreateSession(&context, request, &session), "CreateSession");
    if (!created.ok()) session_id_.clear();
    return created;
  }

  Status Integrate(const std::vector<Vec3>& points, const Pose& sensor_pose,
                   double max_range) override {
    v1::IntegrateScanRequest request;
    request.set_session_id(session_id_);
    request.set_points(server::PointsToBytes(points));
    request.set_frame(v1::FRAME_SENSOR);
    ToProto(sensor_pose, request.mutable_sensor_pose());
    request.set_max_range(max_range);
    grpc::ClientContext context;
    Tag(&context);
    v1::IntegrateScanResponse response;
    return server::FromGrpcStatus(stub_->IntegrateScan(&context, request, &response),
                                  "IntegrateScan");
  }

  StatusOr<PlanAnswer> Plan(const PlanQuery& query) override {
    v1::PlanViewsRequest request;
    request.set_session_id(session_id_);
    request.mutable_synthesis()->set_name(query.synthesis);
    request.mutable_synthesis()->mutable_params()->insert(query.synthesis_params.begin(),
                                                          query.synthesis_params.end());
    request.mutable_metric()->set_name(query.metric);
    request.mutable_metric()->mutable_params()->insert(query.metric_params.begin(),
                                                       query.metric_params.end());
    request.set_top_k(query.top_k);
    request.set_engine(query.engine == EngineKind::kFast ? v1::ENGINE_FAST : v1::ENGINE_REFERENCE);
    request.mutable_stop_criteria()->set_min_relative_information(query.min_relative_information);
    grpc::ClientContext context;
    Tag(&context);
    v1::PlanViewsResponse response;
    VANTAGE_RETURN_IF_ERROR(
        server::FromGrpcStatus(stub_->PlanViews(&context, request, &response), "PlanViews"));
    PlanAnswer answer;
    for (const v1::ScoredView& view : response.views()) {
      Pose pose;
      VANTAGE_RETURN_IF_ERROR(FromProto(view.sensor_pose(), "sensor_pose", &pose));
      answer.views.push_back(pose);
    }
    if (!response.views().empty()) answer.best_score = response.views(0).score();
    answer.stop = response.stop().stop();
    answer.stop_reason = v1::StopReason_Name(response.stop().reason());
    answer.plan_ms = response.timings().total_ms();
    answer.candidates = response.candidates();
    answer.feasible = response.feasible();
    return answer;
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
          server::PointsFromBytes(batch.centers(), "centers", std::size_t(1) << 30, &part));
      centres.insert(centres.end(), part.begin(), part.end());
    }
    VANTAGE_RETURN_IF_ERROR(server::FromGrpcStatus(reader->Finish(), "GetVoxels"));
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
    return server::FromGrpcStatus(reader->Finish(), "ExportModel");
  }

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
    context->AddMetadata("x-session-id", session_id_);
  }

  std::string address_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
  std::string session_id_;
};

}  // namespace

std::unique_ptr<Backend> MakeGrpcBackend(const std::string& address) {
  return std::make_unique<GrpcBackend>(address);
}

}  // namespace vantage::sim_client
