#include <sstream>

#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {
namespace {

// The model file, serialised once under the read lock; chunks are cut from it as the client takes
// them, so the stream holds the file and one chunk, never all the chunks.
class ModelChunks final : public MessageSource<v1::ModelChunk> {
 public:
  ModelChunks(std::string data, std::size_t chunk_bytes)
      : data_(std::move(data)), chunk_bytes_(chunk_bytes) {}

  StatusOr<bool> Next(v1::ModelChunk* chunk) override {
    if (offset_ >= data_.size()) return false;
    chunk->set_data(data_.substr(offset_, chunk_bytes_));
    chunk->set_offset(offset_);
    chunk->set_total_size(data_.size());
    offset_ += chunk_bytes_;
    return true;
  }

 private:
  const std::string data_;
  const std::size_t chunk_bytes_;
  std::size_t offset_ = 0;
};

}  // namespace

StatusOr<std::unique_ptr<MessageSource<v1::ModelChunk>>> ExportModel(
    Call& call, const v1::ExportModelRequest& request) {
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  StatusOr<ModelFormat> format = wire::FromProto(request.format());
  if (!format.ok()) return format.status();
  std::ostringstream file;
  VANTAGE_RETURN_IF_ERROR((*session)->Read()->model().Save(file, *format));
  return std::unique_ptr<MessageSource<v1::ModelChunk>>(
      std::make_unique<ModelChunks>(std::move(file).str(), call.limits().export_chunk_bytes));
}

}  // namespace vantage::server::handlers
