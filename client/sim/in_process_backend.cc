#include <fstream>
#include <optional>

#include "backend.h"
#include "vantage/reconstructor.h"
#include "vantage/workspace_grid.h"

namespace vantage::sim_client {
namespace {

class InProcessBackend final : public Backend {
 public:
  explicit InProcessBackend(std::size_t threads) : pool_(threads), planner_(pool_) {}

  Status CreateSession(const SessionSpec& spec) override {
    VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(spec.sensor));
    VANTAGE_RETURN_IF_ERROR(ValidateFreeFlyerConfig(spec.robot));
    StatusOr<PartialModel> model = PartialModel::Create(spec.model);
    if (!model.ok()) return model.status();
    model_.emplace(std::move(*model));
    sensor_.emplace(spec.sensor);
    robot_.emplace(spec.robot);
    first_best_.reset();
    return Status::Ok();
  }

  Status Integrate(const std::vector<Vec3>& points, const Pose& sensor_pose,
                   double max_range) override {
    std::vector<Vec3> world(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) world[i] = sensor_pose * points[i];
    IntegrationOptions options;
    options.pool = &pool_;
    return model_->Integrate(world, sensor_pose.translation(), max_range, options).status();
  }

  StatusOr<PlanAnswer> Plan(const PlanQuery& query) override {
    PlanRequest request;
    request.synthesis = query.synthesis;
    request.synthesis_params = query.synthesis_params;
    request.metric = query.metric;
    request.metric_params = query.metric_params;
    request.engine = query.engine;
    request.top_k = query.top_k;
    StatusOr<PlanResult> result = planner_.Plan(*model_, *sensor_, *robot_, request);
    if (!result.ok()) return result.status();
    PlanAnswer answer;
    for (const ScoredView& view : result->views) answer.views.push_back(view.view.sensor_pose);
    answer.plan_ms = result->timings.total_ms;
    answer.candidates = result->candidates;
    answer.feasible = result->feasible;
    if (result->views.empty()) {
      answer.stop = true;
      answer.stop_reason = StopReasonName(StopReason::kNoFeasibleCandidate);
      return answer;
    }
    answer.best_score = result->views.front().score;
    if (!first_best_) first_best_ = answer.best_score;
    StopCriteria criteria;
    criteria.min_relative_information = query.min_relative_information;
    const StopReason reason = SuggestStop(*result, *first_best_, criteria);
    answer.stop = reason != StopReason::kNone;
    answer.stop_reason = StopReasonName(reason);
    return answer;
  }

  StatusOr<std::vector<Vec3>> OccupiedCentres() override {
    std::vector<Vec3> centres;
    for (const VoxelKey& key : model_->VoxelsOfClass(VoxelClass::kOccupied)) {
      centres.push_back(model_->CenterOf(key));
    }
    return centres;
  }

  Status ExportModel(const std::string& path) override {
    std::ofstream file(path, std::ios::binary);
    if (!file) return Status::InvalidArgument("cannot write " + path);
    return model_->Save(file, ModelFormat::kBinary);
  }

  void Close() override { model_.reset(); }

 private:
  ThreadPool pool_;
  Planner planner_;
  std::optional<PartialModel> model_;
  std::optional<Sensor> sensor_;
  std::optional<FreeFlyer> robot_;
  std::optional<double> first_best_;
};

}  // namespace

std::unique_ptr<Backend> MakeInProcessBackend(std::size_t threads) {
  return std::make_unique<InProcessBackend>(threads);
}

}  // namespace vantage::sim_client
