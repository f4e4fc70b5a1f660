#include "handlers/handlers.h"

namespace vantage::server::handlers {

Status ListSessions(Call& call, const v1::ListSessionsRequest&,
                    v1::ListSessionsResponse* response) {
  for (const std::shared_ptr<Session>& session : call.sessions().List(call.tenant())) {
    Describe(*session, response->add_sessions());
  }
  return Status::Ok();
}

}  // namespace vantage::server::handlers
