#include "handlers/handlers.h"

namespace vantage::server::handlers {

Status DeleteSession(Call& call, const v1::DeleteSessionRequest& request,
                     v1::DeleteSessionResponse*) {
  return call.sessions().Delete(request.session_id(), call.tenant());
}

}  // namespace vantage::server::handlers
