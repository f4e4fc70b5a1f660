// The RPC handlers, one file each: validate, convert, call core, convert back. They run on the
// work queue inside the call wrapper (call.h), which guards them and finishes the call.
#pragma once

#include "call.h"
#include "vantage/v1/planner.pb.h"

namespace vantage::server::handlers {

namespace v1 = ::vantage::v1;

// The names of the robot's state variables, for an answer's robot_state_names.
inline void AddStateNames(const Robot& robot,
                          google::protobuf::RepeatedPtrField<std::string>* names) {
  for (std::string& name : robot.StateNames()) names->Add(std::move(name));
}

Status CreateSession(Call& call, const v1::CreateSessionRequest& request, v1::Session* response);
Status GetSession(Call& call, const v1::GetSessionRequest& request, v1::Session* response);
Status ListSessions(Call& call, const v1::ListSessionsRequest& request,
                    v1::ListSessionsResponse* response);
Status DeleteSession(Call& call, const v1::DeleteSessionRequest& request,
                     v1::DeleteSessionResponse* response);
Status IntegrateScan(Call& call, const v1::IntegrateScanRequest& request,
                     v1::IntegrateScanResponse* response);
Status PlanViews(Call& call, const v1::PlanViewsRequest& request, v1::PlanViewsResponse* response);
Status PlanPath(Call& call, const v1::PlanPathRequest& request, v1::PlanPathResponse* response);
Status EvaluateViews(Call& call, const v1::EvaluateViewsRequest& request,
                     v1::EvaluateViewsResponse* response);
Status ListMethods(Call& call, const v1::ListMethodsRequest& request,
                   v1::ListMethodsResponse* response);
StatusOr<std::unique_ptr<MessageSource<v1::ModelChunk>>> ExportModel(
    Call& call, const v1::ExportModelRequest& request);
StatusOr<std::unique_ptr<MessageSource<v1::VoxelBatch>>> GetVoxels(
    Call& call, const v1::GetVoxelsRequest& request);
std::unique_ptr<MessageSink<v1::ImportModelChunk, v1::Session>> ImportModel(Call& call);

// The session's description, as CreateSession, GetSession and ListSessions answer it.
void Describe(const Session& session, v1::Session* proto);

}  // namespace vantage::server::handlers
