#include "planner_service.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <mutex>
#include <shared_mutex>
#include <sstream>

#include "conversions.h"
#include "status_mapping.h"
#include "vantage/reconstructor.h"
#include "vantage/workspace_grid.h"

namespace vantage::server {
namespace {

using SteadyClock = std::chrono::steady_clock;

double MillisecondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

void LogCall(const char* method, const std::string& session_id, const Status& status, double ms) {
  const std::string& session = session_id.empty() ? std::string("-") : session_id;
  if (status.ok()) {
    spdlog::info("rpc={} session={} status=OK ms={:.2f}", method, session, ms);
  } else {
    spdlog::info("rpc={} session={} status={} ms={:.2f} error=\"{}\"", method, session,
                 StatusCodeName(status.code()), ms, status.message());
  }
}

// A server-streaming call whose messages are computed up front on the work queue, then written
// one after another.
template <typename Message>
class BufferedWriter final : public grpc::ServerWriteReactor<Message> {
 public:
  BufferedWriter(const char* method, std::string session_id)
      : method_(method), session_id_(std::move(session_id)), start_(SteadyClock::now()) {}

  // Called once, from the worker: either an error or the messages to send.
  void Begin(const Status& status, std::vector<Message> messages) {
    status_ = status;
    if (!status.ok()) {
      this->Finish(ToGrpcStatus(status));
      return;
    }
    messages_ = std::move(messages);
    WriteNext();
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {
      status_ = Status::Cancelled("the client went away during the stream");
      this->Finish(ToGrpcStatus(status_));
      return;
    }
    WriteNext();
  }

  void OnDone() override {
    LogCall(method_, session_id_, status_, MillisecondsSince(start_));
    delete this;
  }

 private:
  void WriteNext() {
    if (next_ < messages_.size()) {
      this->StartWrite(&messages_[next_++]);
    } else {
      this->Finish(grpc::Status::OK);
    }
  }

  const char* method_;
  std::string session_id_;
  SteadyClock::time_point start_;
  Status status_;
  std::vector<Message> messages_;
  std::size_t next_ = 0;
};

}  // namespace

StopCheck StopFor(grpc::CallbackServerContext* context) {
  const std::chrono::system_clock::time_point deadline = context->deadline();
  return [context, deadline]() {
    if (std::chrono::system_clock::now() >= deadline) {
      return Status::DeadlineExceeded("the client's deadline passed");
    }
    if (context->IsCancelled()) return Status::Cancelled("the client cancelled the call");
    return Status::Ok();
  };
}

PlannerService::PlannerService(SessionStore& sessions, WorkQueue& work, ThreadPool& pool,
                               ServiceLimits limits)
    : sessions_(sessions), work_(work), pool_(pool), planner_(pool), limits_(limits) {}

grpc::ServerUnaryReactor* PlannerService::RunUnary(grpc::CallbackServerContext* context,
                                                   const char* method, std::string session_id,
                                                   std::function<Status(std::string&)> body) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  const SteadyClock::time_point start = SteadyClock::now();
  work_.Submit([reactor, context, method, session_id = std::move(session_id),
                body = std::move(body), start]() mutable {
    Status status = PollStop(StopFor(context));  // it may have waited in the queue
    if (status.ok()) {
      try {
        status = body(session_id);
      } catch (const std::exception& error) {
        // A broken invariant: report it, keep serving other calls.
        spdlog::error("rpc={} failed with an exception: {}", method, error.what());
        status = Status::Internal(std::string("internal error: ") + error.what());
      }
    }
    LogCall(method, session_id, status, MillisecondsSince(start));
    reactor->Finish(ToGrpcStatus(status));
  });
  return reactor;
}

grpc::ServerUnaryReactor* PlannerService::CreateSession(grpc::CallbackServerContext* context,
                                                        const v1::CreateSessionRequest* request,
                                                        v1::Session* response) {
  return RunUnary(context, "CreateSession", "",
                  [this, request, response](std::string& log_session) {
                    SessionSettings settings;
                    VANTAGE_RETURN_IF_ERROR(FromProto(request->config(), &settings));
                    StatusOr<std::shared_ptr<Session>> session =
                        sessions_.Create(settings, request->session_id());
                    if (!session.ok()) return session.status();
                    std::shared_lock lock((*session)->model_mutex);
                    ToProto(**session, response);
                    log_session = (*session)->id;
                    return Status::Ok();
                  });
}

grpc::ServerUnaryReactor* PlannerService::GetSession(grpc::CallbackServerContext* context,
                                                     const v1::GetSessionRequest* request,
                                                     v1::Session* response) {
  return RunUnary(
      context, "GetSession", request->session_id(), [this, request, response](std::string&) {
        StatusOr<std::shared_ptr<Session>> session = sessions_.Get(request->session_id());
        if (!session.ok()) return session.status();
        std::shared_lock lock((*session)->model_mutex);
        ToProto(**session, response);
        return Status::Ok();
      });
}

grpc::ServerUnaryReactor* PlannerService::ListSessions(grpc::CallbackServerContext* context,
                                                       const v1::ListSessionsRequest*,
                                                       v1::ListSessionsResponse* response) {
  return RunUnary(context, "ListSessions", "", [this, response](std::string&) {
    for (const std::shared_ptr<Session>& session : sessions_.List()) {
      std::shared_lock lock(session->model_mutex);
      ToProto(*session, response->add_sessions());
    }
    return Status::Ok();
  });
}

grpc::ServerUnaryReactor* PlannerService::DeleteSession(grpc::CallbackServerContext* context,
                                                        const v1::DeleteSessionRequest* request,
                                                        v1::DeleteSessionResponse*) {
  return RunUnary(context, "DeleteSession", request->session_id(), [this, request](std::string&) {
    return sessions_.Delete(request->session_id());
  });
}

grpc::ServerUnaryReactor* PlannerService::IntegrateScan(grpc::CallbackServerContext* context,
                                                        const v1::IntegrateScanRequest* request,
                                                        v1::IntegrateScanResponse* response) {
  return RunUnary(
      context, "IntegrateScan", request->session_id(), [this, request, response](std::string&) {
        const SteadyClock::time_point start = SteadyClock::now();
        StatusOr<std::shared_ptr<Session>> found = sessions_.Get(request->session_id());
        if (!found.ok()) return found.status();
        Session& session = **found;
        if (request->frame() != v1::FRAME_SENSOR && request->frame() != v1::FRAME_WORLD) {
          return Status::InvalidArgument("frame must be FRAME_SENSOR or FRAME_WORLD");
        }
        Pose sensor_pose;
        if (request->has_sensor_pose()) {
          VANTAGE_RETURN_IF_ERROR(FromProto(request->sensor_pose(), "sensor_pose", &sensor_pose));
        } else if (request->has_robot_pose()) {
          Pose body;
          VANTAGE_RETURN_IF_ERROR(FromProto(request->robot_pose(), "robot_pose", &body));
          sensor_pose = body * session.settings.robot.sensor_mount;
        } else {
          return Status::InvalidArgument("one of sensor_pose or robot_pose is required");
        }
        double max_range = session.settings.sensor.max_depth;
        if (request->has_max_range()) {
          if (std::isnan(request->max_range())) {
            return Status::InvalidArgument("max_range must not be NaN");
          }
          max_range = request->max_range();
        }
        std::vector<Vec3> points;
        VANTAGE_RETURN_IF_ERROR(
            PointsFromBytes(request->points(), "points", limits_.max_points, &points));
        if (request->frame() == v1::FRAME_SENSOR) {
          for (Vec3& point : points) point = sensor_pose * point;
        }
        std::unique_lock lock(session.model_mutex);
        IntegrationOptions options;
        options.pool = &pool_;
        StatusOr<IntegrationStats> stats =
            session.model.Integrate(points, sensor_pose.translation(), max_range, options);
        if (!stats.ok()) return stats.status();
        response->set_points(stats->points);
        response->set_points_beyond_range(stats->points_beyond_range);
        response->set_integration_ms(MillisecondsSince(start));
        ToProto(session.model.Stats(), response->mutable_stats());
        return Status::Ok();
      });
}

grpc::ServerUnaryReactor* PlannerService::PlanViews(grpc::CallbackServerContext* context,
                                                    const v1::PlanViewsRequest* request,
                                                    v1::PlanViewsResponse* response) {
  const SteadyClock::time_point received = SteadyClock::now();
  return RunUnary(
      context, "PlanViews", request->session_id(),
      [this, context, request, response, received](std::string&) {
        const double queue_ms = MillisecondsSince(received);
        StatusOr<std::shared_ptr<Session>> found = sessions_.Get(request->session_id());
        if (!found.ok()) return found.status();
        Session& session = **found;
        PlanRequest plan_request;
        VANTAGE_RETURN_IF_ERROR(FromProto(*request, limits_.default_engine, &plan_request));
        std::shared_lock lock(session.model_mutex);
        StatusOr<PlanResult> result = planner_.Plan(session.model, session.sensor, session.robot,
                                                    plan_request, StopFor(context));
        if (!result.ok()) return result.status();
        for (const ScoredView& view : result->views) ToProto(view, true, response->add_views());
        response->set_candidates(result->candidates);
        response->set_feasible(result->feasible);
        response->set_voxel_visits(result->voxel_visits);
        ToProto(result->timings, response->mutable_timings());
        response->mutable_timings()->set_queue_ms(queue_ms);

        const v1::StopCriteria& criteria = request->stop_criteria();
        StopReason reason = StopReason::kNone;
        std::ostringstream detail;
        if (criteria.max_scans() > 0 && session.model.scans_integrated() >= criteria.max_scans()) {
          reason = StopReason::kIterationBudget;
          detail << session.model.scans_integrated() << " scans integrated, the budget is "
                 << criteria.max_scans();
        } else if (result->views.empty()) {
          reason = StopReason::kNoFeasibleCandidate;
          detail << "none of " << result->candidates << " candidates is feasible";
        } else {
          const double best = result->views.front().score;
          const double first = session.FirstBestScore(plan_request.metric, best);
          StopCriteria core_criteria;
          core_criteria.min_information = criteria.min_information();
          core_criteria.min_relative_information = criteria.min_relative_information();
          reason = SuggestStop(*result, first, core_criteria);
          detail << "best " << plan_request.metric << " score " << best
                 << ", the session's first was " << first;
        }
        v1::StopSuggestion* stop = response->mutable_stop();
        stop->set_stop(reason != StopReason::kNone);
        stop->set_reason(ToProto(reason));
        stop->set_detail(detail.str());
        return Status::Ok();
      });
}

grpc::ServerUnaryReactor* PlannerService::EvaluateViews(grpc::CallbackServerContext* context,
                                                        const v1::EvaluateViewsRequest* request,
                                                        v1::EvaluateViewsResponse* response) {
  return RunUnary(
      context, "EvaluateViews", request->session_id(),
      [this, context, request, response](std::string&) {
        StatusOr<std::shared_ptr<Session>> found = sessions_.Get(request->session_id());
        if (!found.ok()) return found.status();
        Session& session = **found;
        if (request->sensor_poses().empty()) {
          return Status::InvalidArgument("sensor_poses is empty");
        }
        if (std::size_t(request->sensor_poses_size()) > limits_.max_evaluated_views) {
          return Status::ResourceExhausted(
              "sensor_poses holds " + std::to_string(request->sensor_poses_size()) +
              " views; the limit is " + std::to_string(limits_.max_evaluated_views));
        }
        std::vector<Pose> poses(std::size_t(request->sensor_poses_size()));
        for (int i = 0; i < request->sensor_poses_size(); ++i) {
          VANTAGE_RETURN_IF_ERROR(FromProto(request->sensor_poses(i),
                                            "sensor_poses[" + std::to_string(i) + "]",
                                            &poses[std::size_t(i)]));
        }
        StatusOr<EngineKind> engine = FromProto(request->engine(), limits_.default_engine);
        if (!engine.ok()) return engine.status();
        const std::string metric =
            request->metric().name().empty() ? std::string("fig") : request->metric().name();
        const ParamMap params(request->metric().params().begin(), request->metric().params().end());
        std::shared_lock lock(session.model_mutex);
        StatusOr<Planner::Evaluation> evaluation =
            planner_.Evaluate(session.model, session.sensor, session.robot, poses, metric, params,
                              *engine, StopFor(context));
        if (!evaluation.ok()) return evaluation.status();
        for (std::size_t i = 0; i < evaluation->views.size(); ++i) {
          ToProto(evaluation->views[i], evaluation->feasible[i], response->add_views());
        }
        response->set_voxel_visits(evaluation->voxel_visits);
        return Status::Ok();
      });
}

grpc::ServerUnaryReactor* PlannerService::ListMethods(grpc::CallbackServerContext* context,
                                                      const v1::ListMethodsRequest*,
                                                      v1::ListMethodsResponse* response) {
  // Static data: answered on the gRPC thread, it does not block.
  const SteadyClock::time_point start = SteadyClock::now();
  for (const SynthesisInfo& info : RegisteredSynthesisMethods()) {
    ToProto(info, response->add_synthesis_methods());
  }
  for (const MetricInfo& info : RegisteredMetrics()) ToProto(info, response->add_metrics());
  LogCall("ListMethods", "", Status::Ok(), MillisecondsSince(start));
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerWriteReactor<v1::ModelChunk>* PlannerService::ExportModel(
    grpc::CallbackServerContext*, const v1::ExportModelRequest* request) {
  auto* writer = new BufferedWriter<v1::ModelChunk>("ExportModel", request->session_id());
  work_.Submit([this, request, writer]() {
    StatusOr<std::shared_ptr<Session>> found = sessions_.Get(request->session_id());
    if (!found.ok()) return writer->Begin(found.status(), {});
    StatusOr<ModelFormat> format = FromProto(request->format());
    if (!format.ok()) return writer->Begin(format.status(), {});
    std::ostringstream file;
    {
      std::shared_lock lock((*found)->model_mutex);
      const Status saved = (*found)->model.Save(file, *format);
      if (!saved.ok()) return writer->Begin(saved, {});
    }
    const std::string data = file.str();
    std::vector<v1::ModelChunk> chunks;
    for (std::size_t offset = 0; offset < data.size(); offset += limits_.export_chunk_bytes) {
      v1::ModelChunk& chunk = chunks.emplace_back();
      chunk.set_data(data.substr(offset, limits_.export_chunk_bytes));
      chunk.set_offset(offset);
      chunk.set_total_size(data.size());
    }
    writer->Begin(Status::Ok(), std::move(chunks));
  });
  return writer;
}

grpc::ServerWriteReactor<v1::VoxelBatch>* PlannerService::GetVoxels(
    grpc::CallbackServerContext*, const v1::GetVoxelsRequest* request) {
  auto* writer = new BufferedWriter<v1::VoxelBatch>("GetVoxels", request->session_id());
  work_.Submit([this, request, writer]() {
    StatusOr<std::shared_ptr<Session>> found = sessions_.Get(request->session_id());
    if (!found.ok()) return writer->Begin(found.status(), {});
    Session& session = **found;
    bool wanted[6] = {false, false, false, false, false, false};  // by v1::VoxelClass
    if (request->classes().empty()) wanted[v1::VOXEL_CLASS_OCCUPIED] = true;
    for (int value : request->classes()) {
      if (value <= v1::VOXEL_CLASS_UNSPECIFIED || value > v1::VOXEL_CLASS_FRONTIER_UNKNOWN) {
        return writer->Begin(
            Status::InvalidArgument("classes: " + std::to_string(value) + " is not a voxel class"),
            {});
      }
      wanted[value] = true;
    }
    Box box = session.settings.model.workspace;
    if (request->has_box()) {
      Status valid = FromProto(request->box().min(), "box.min", &box.min);
      if (valid.ok()) valid = FromProto(request->box().max(), "box.max", &box.max);
      if (valid.ok()) valid = ValidateBox(box, "box");
      if (!valid.ok()) return writer->Begin(valid, {});
    }
    const std::uint32_t batch_size = request->has_batch_size() ? request->batch_size() : 65536;
    if (batch_size < 1 || batch_size > 1000000) {
      return writer->Begin(Status::InvalidArgument("batch_size must be in [1, 1000000]"), {});
    }
    std::vector<v1::VoxelBatch> batches;
    std::vector<Vec3> centres;
    const auto flush = [&](v1::VoxelBatch* batch) {
      batch->set_resolution(session.model.resolution());
      batch->set_centers(PointsToBytes(centres));
      centres.clear();
    };
    std::shared_lock lock(session.model_mutex);
    const WorkspaceGrid grid(session.model);
    bool batch_open = false;  // batches.back() is being filled
    for (std::uint32_t index : grid.WorkspaceIndices()) {
      const VoxelClass voxel_class = grid.Class(index);
      const bool match =
          wanted[ToProto(voxel_class)] ||
          (wanted[v1::VOXEL_CLASS_VISIBLE_UNKNOWN] && grid.IsVisibleUnknown(index)) ||
          (wanted[v1::VOXEL_CLASS_FRONTIER_UNKNOWN] && grid.IsFrontierUnknown(index));
      if (!match) continue;
      const Vec3 centre = session.model.CenterOf(grid.KeyAt(index));
      if (!box.Contains(centre)) continue;
      if (!batch_open) batches.emplace_back();
      batch_open = true;
      centres.push_back(centre);
      batches.back().add_probabilities(float(grid.Probability(index)));
      batches.back().add_classes(ToProto(voxel_class));
      if (centres.size() == batch_size) {
        flush(&batches.back());
        batch_open = false;
      }
    }
    if (batch_open) flush(&batches.back());
    writer->Begin(Status::Ok(), std::move(batches));
  });
  return writer;
}

}  // namespace vantage::server
