#include <sstream>

#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {
namespace {

// The file's chunks, gathered as they come (bounded), then loaded into a new session.
class ModelImport final : public MessageSink<v1::ImportModelChunk, v1::Session> {
 public:
  Status Add(const v1::ImportModelChunk& chunk) override {
    if (first_) {
      first_ = false;
      header_ = chunk;
      header_.clear_data();
    } else if (chunk.has_config() || !chunk.session_id().empty() || chunk.format() != 0) {
      return Status::InvalidArgument("config, session_id and format go in the first chunk only");
    }
    if (data_.size() + chunk.data().size() > limit_) {
      return Status::ResourceExhausted("the model file is larger than the server's limit of " +
                                       std::to_string(limit_ >> 20) + " MiB")
          .WithSubject("server:max_import_bytes");
    }
    data_ += chunk.data();
    return Status::Ok();
  }

  Status Finish(Call& call, v1::Session* response) override {
    if (first_) return Status::InvalidArgument("no chunk was sent");
    if (data_.empty()) return Status::InvalidArgument("data is empty");
    StatusOr<ModelFormat> format = wire::FromProto(header_.format());
    if (!format.ok()) return format.status();
    SessionConfig config;
    // The file's resolution is the model's: the config's own is replaced before it is checked.
    v1::SessionConfig proto = header_.config();
    proto.mutable_model()->clear_resolution();
    VANTAGE_RETURN_IF_ERROR(wire::FromProto(proto, &config));
    StatusOr<PartialModel> model =
        PartialModel::Load(std::string_view(data_), *format, config.model);
    if (!model.ok()) return model.status();
    config.model = model->config();
    // The session's snapshot of the workspace is made with it: refused before it is.
    VANTAGE_RETURN_IF_ERROR(call.sessions().CheckRoomFor(config, call.tenant()));
    StatusOr<PlanningSession> planning = PlanningSession::Restore(config, std::move(*model), {});
    if (!planning.ok()) return planning.status();
    StatusOr<std::shared_ptr<Session>> session =
        call.sessions().Create(std::move(*planning), header_.session_id(), call.tenant());
    if (!session.ok()) return session.status();
    call.set_session_id((*session)->id());
    Describe(**session, response);
    return Status::Ok();
  }

  explicit ModelImport(std::size_t limit) : limit_(limit) {}

 private:
  const std::size_t limit_;
  bool first_ = true;
  v1::ImportModelChunk header_;
  std::string data_;
};

}  // namespace

std::unique_ptr<MessageSink<v1::ImportModelChunk, v1::Session>> ImportModel(Call& call) {
  return std::make_unique<ModelImport>(call.limits().max_import_bytes);
}

}  // namespace vantage::server::handlers
