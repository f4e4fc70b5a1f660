#include "handlers/answer_size.h"
#include "handlers/handlers.h"
#include "vantage/voxel_query.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {
namespace {

// Batches of the matching voxels, made one at a time from a snapshot taken under the read lock:
// the stream holds the snapshot and one batch, never the whole answer.
class VoxelBatches final : public MessageSource<v1::VoxelBatch> {
 public:
  VoxelBatches(VoxelCursor cursor, double resolution, std::uint32_t batch_size)
      : cursor_(std::move(cursor)), resolution_(resolution), batch_size_(batch_size) {}

  StatusOr<bool> Next(v1::VoxelBatch* batch) override {
    voxels_.clear();
    if (!cursor_.Next(batch_size_, &voxels_)) return false;
    wire::ToProto(voxels_, resolution_, batch);
    return true;
  }

 private:
  VoxelCursor cursor_;
  const double resolution_;
  const std::uint32_t batch_size_;
  std::vector<VoxelRecord> voxels_;
};

}  // namespace

StatusOr<std::unique_ptr<MessageSource<v1::VoxelBatch>>> GetVoxels(
    Call& call, const v1::GetVoxelsRequest& request) {
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  VoxelQuery query;
  VANTAGE_RETURN_IF_ERROR(wire::FromProto(request, &query));
  // A voxel: its centre (12 bytes), probability (4) and class (up to 2, packed).
  constexpr std::size_t kVoxelBytes = 18, kBatchBytes = 64;
  const std::size_t fits = (call.limits().max_message_bytes - kBatchBytes) / kVoxelBytes;
  const std::uint32_t batch_size =
      request.has_batch_size()
          ? request.batch_size()
          : std::uint32_t(std::min<std::size_t>(call.limits().default_voxel_batch, fits));
  if (batch_size < 1 || batch_size > 1000000) {
    return Status::InvalidArgument("batch_size must be in [1, 1000000]");
  }
  VANTAGE_RETURN_IF_ERROR(CheckAnswerFits("batch_size", batch_size, kVoxelBytes, kBatchBytes,
                                          call.limits().max_message_bytes));
  std::shared_ptr<const WorkspaceGrid> grid;
  {
    const Session::ReadAccess planning = (*session)->Read();
    grid = std::make_shared<const WorkspaceGrid>(planning->model());
  }
  return std::unique_ptr<MessageSource<v1::VoxelBatch>>(std::make_unique<VoxelBatches>(
      VoxelCursor(std::move(grid), query), (*session)->config().model.resolution, batch_size));
}

}  // namespace vantage::server::handlers
