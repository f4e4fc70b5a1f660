#include "handlers/handlers.h"
#include "vantage/wire/conversions.h"

namespace vantage::server::handlers {

void Describe(const Session& session, v1::Session* proto) {
  const Session::ReadAccess planning = session.Read();
  wire::ToProto(session.id(), session.config(), planning->model().Stats(), session.created_ms(),
                session.last_used_ms(), proto);
  proto->set_last_sequence(session.last_sequence());
  proto->set_tenant(session.tenant());
  for (const auto& [code, count] : session.warning_counts()) {
    v1::ScanWarningCount* counted = proto->add_scan_warnings();
    counted->set_code(wire::ToProto(code));
    counted->set_count(count);
  }
  AddStateNames(planning->robot(), proto->mutable_robot_state_names());
}

Status GetSession(Call& call, const v1::GetSessionRequest& request, v1::Session* response) {
  StatusOr<std::shared_ptr<Session>> session =
      call.sessions().Get(request.session_id(), call.tenant());
  if (!session.ok()) return session.status();
  Describe(**session, response);
  return Status::Ok();
}

}  // namespace vantage::server::handlers
