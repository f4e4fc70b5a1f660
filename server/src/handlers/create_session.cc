#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

Status CreateSession(Call& call, const v1::CreateSessionRequest& request, v1::Session* response) {
  SessionConfig config;
  VANTAGE_RETURN_IF_ERROR(wire::FromProto(request.config(), &config));
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Create(config, request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  call.set_session_id((*session)->id());
  Describe(**session, response);
  return Status::Ok();
}

}  // namespace vantage::server::handlers
