#include <fstream>
#include <optional>
#include <sstream>

#include "backend.h"

namespace vantage::sim_client {
namespace {

class InProcessBackend final : public Backend {
 public:
  explicit InProcessBackend(std::size_t threads) : pool_(threads), planner_(pool_) {}

  Status CreateSession(const SessionConfig& config) override {
    StatusOr<PlanningSession> session = PlanningSession::Create(config);
    if (!session.ok()) return session.status();
    session_.emplace(std::move(*session));
    return Status::Ok();
  }

  Status ImportSession(const SessionConfig& config, const std::string& file_data,
                       ModelFormat format) override {
    std::istringstream file(file_data);
    StatusOr<PartialModel> model = PartialModel::Load(file, format, config.model);
    if (!model.ok()) return model.status();
    SessionConfig loaded = config;
    loaded.model = model->config();
    StatusOr<PlanningSession> session = PlanningSession::Restore(loaded, std::move(*model), {});
    if (!session.ok()) return session.status();
    session_.emplace(std::move(*session));
    return Status::Ok();
  }

  Status AttachSession(const std::string&) override {
    return Status::InvalidArgument("--resume goes on with a session of a server: give --server");
  }

  StatusOr<IntegrationStats> Integrate(const Scan& scan) override {
    IntegrationOptions options;
    options.pool = &pool_;
    return session_->Integrate(scan, options);
  }

  StatusOr<PlannedViews> Plan(const PlanRequest& request, const StopCriteria& criteria) override {
    return session_->Plan(planner_, request, criteria);
  }

  StatusOr<std::vector<Vec3>> OccupiedCentres() override {
    std::vector<Vec3> centres;
    for (const VoxelKey& key : session_->model().VoxelsOfClass(VoxelClass::kOccupied)) {
      centres.push_back(session_->model().CenterOf(key));
    }
    return centres;
  }

  Status ExportModel(const std::string& path) override {
    std::ofstream file(path, std::ios::binary);
    if (!file) return Status::InvalidArgument("cannot write " + path);
    return session_->model().Save(file, ModelFormat::kBinary);
  }

  std::string SessionId() const override { return ""; }
  void Close() override { session_.reset(); }

 private:
  ThreadPool pool_;
  Planner planner_;
  std::optional<PlanningSession> session_;
};

}  // namespace

std::unique_ptr<Backend> MakeInProcessBackend(std::size_t threads) {
  return std::make_unique<InProcessBackend>(threads);
}

}  // namespace vantage::sim_client
