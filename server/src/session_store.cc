#include "session_store.h"

#include <chrono>

#include "vantage/wire/conversions.h"
#include "vantage/wire/session_id.h"

namespace vantage::server {

std::int64_t SessionStore::SystemNowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

SessionStore::SessionStore(std::size_t max_sessions, std::int64_t ttl_ms, Clock clock,
                           StateStore* state)
    : max_sessions_(max_sessions), ttl_ms_(ttl_ms), clock_(std::move(clock)), state_(state) {}

StatusOr<std::shared_ptr<Session>> SessionStore::Create(const SessionConfig& config,
                                                        const std::string& requested_id) {
  VANTAGE_RETURN_IF_ERROR(ValidateSessionConfig(config));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (sessions_.size() >= max_sessions_) {
      return Status::ResourceExhausted("the server holds its maximum of " +
                                       std::to_string(max_sessions_) +
                                       " sessions; delete one or wait for idle ones to expire");
    }
  }
  StatusOr<PlanningSession> planning = PlanningSession::Create(config);
  if (!planning.ok()) return planning.status();
  return Create(std::move(*planning), requested_id);
}

StatusOr<std::shared_ptr<Session>> SessionStore::Create(PlanningSession planning,
                                                        const std::string& requested_id) {
  if (!requested_id.empty() && !wire::IsSessionId(requested_id)) {
    return Status::InvalidArgument("session_id must be 32 lower-case hex digits, got '" +
                                   requested_id + "'");
  }
  std::string id = requested_id.empty() ? wire::NewSessionId() : requested_id;
  {
    // Checked before the files are written; checked again when the session is entered.
    std::lock_guard<std::mutex> lock(mutex_);
    if (sessions_.size() >= max_sessions_) {
      return Status::ResourceExhausted("the server holds its maximum of " +
                                       std::to_string(max_sessions_) +
                                       " sessions; delete one or wait for idle ones to expire");
    }
    if (sessions_.count(id) > 0) return Status::AlreadyExists("session_id '" + id + "' is taken");
  }
  const std::int64_t now = clock_();
  std::shared_ptr<SessionFiles> files;
  if (state_ != nullptr) {
    state::SessionRecord record;
    record.set_session_id(id);
    wire::ToProto(planning.config(), record.mutable_config());
    record.set_created_unix_ms(now);
    if (planning.model().HasMeasurements()) {
      // A session that starts with a model (an import) starts with it as its snapshot.
      StatusOr<std::shared_ptr<SessionFiles>> created = state_->Create(record);
      if (!created.ok()) return created.status();
      files = std::move(*created);
      const Status snapshot = files->Compact(planning.model(), 0, 0);
      if (!snapshot.ok()) {
        files->Remove(false);
        return snapshot;
      }
    } else {
      StatusOr<std::shared_ptr<SessionFiles>> created = state_->Create(record);
      if (!created.ok()) return created.status();
      files = std::move(*created);
    }
  }
  auto session = std::make_shared<Session>(id, std::move(planning), now, files);
  std::lock_guard<std::mutex> lock(mutex_);
  if (sessions_.size() >= max_sessions_ || sessions_.count(id) > 0) {  // filled meanwhile
    if (files) files->Remove(false);
    if (sessions_.count(id) > 0) return Status::AlreadyExists("session_id '" + id + "' is taken");
    return Status::ResourceExhausted("the server holds its maximum of " +
                                     std::to_string(max_sessions_) + " sessions");
  }
  sessions_.emplace(std::move(id), session);
  return session;
}

void SessionStore::Adopt(std::shared_ptr<Session> session) {
  std::lock_guard<std::mutex> lock(mutex_);
  sessions_[session->id()] = std::move(session);
}

StatusOr<std::shared_ptr<Session>> SessionStore::Get(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) {
    return Status::NotFound("session_id '" + id + "' does not name a live session");
  }
  it->second->Touch(clock_());
  return it->second;
}

Status SessionStore::Delete(const std::string& id) {
  std::shared_ptr<Session> session;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) {
      return Status::NotFound("session_id '" + id + "' does not name a live session");
    }
    session = std::move(it->second);
    sessions_.erase(it);
  }
  if (session->files() != nullptr) {
    const Session::WriteAccess quiet = session->Write();  // no call of it is writing meanwhile
    session->files()->Remove(false);
  }
  return Status::Ok();
}

std::vector<std::shared_ptr<Session>> SessionStore::List() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<Session>> sessions;
  for (const auto& [id, session] : sessions_) sessions.push_back(session);
  return sessions;
}

std::size_t SessionStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.size();
}

std::vector<std::string> SessionStore::EvictIdle() {
  std::vector<std::string> evicted;
  if (ttl_ms_ <= 0) return evicted;
  const std::int64_t now = clock_();
  std::vector<std::shared_ptr<Session>> gone;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      if (now - it->second->last_used_ms() > ttl_ms_) {
        evicted.push_back(it->first);
        gone.push_back(std::move(it->second));
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const std::shared_ptr<Session>& session : gone) {
    if (session->files() == nullptr) continue;
    const Session::WriteAccess quiet = session->Write();
    session->files()->Remove(state_->options().keep_evicted);
  }
  return evicted;
}

}  // namespace vantage::server
