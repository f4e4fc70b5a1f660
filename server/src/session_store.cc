#include "session_store.h"

#include <chrono>

#include "vantage/wire/session_id.h"

namespace vantage::server {

std::int64_t SessionStore::SystemNowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

SessionStore::SessionStore(std::size_t max_sessions, std::int64_t ttl_ms, Clock clock)
    : max_sessions_(max_sessions), ttl_ms_(ttl_ms), clock_(std::move(clock)) {}

StatusOr<std::shared_ptr<Session>> SessionStore::Create(const SessionConfig& config,
                                                        const std::string& requested_id) {
  if (!requested_id.empty() && !wire::IsSessionId(requested_id)) {
    return Status::InvalidArgument("session_id must be 32 lower-case hex digits, got '" +
                                   requested_id + "'");
  }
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
  std::string id = requested_id.empty() ? wire::NewSessionId() : requested_id;
  auto session = std::make_shared<Session>(id, std::move(*planning), clock_());
  std::lock_guard<std::mutex> lock(mutex_);
  if (sessions_.size() >= max_sessions_) {  // filled while the model was built
    return Status::ResourceExhausted("the server holds its maximum of " +
                                     std::to_string(max_sessions_) + " sessions");
  }
  if (sessions_.count(id) > 0) {
    return Status::AlreadyExists("session_id '" + id + "' is taken");
  }
  sessions_.emplace(std::move(id), session);
  return session;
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
  std::lock_guard<std::mutex> lock(mutex_);
  if (sessions_.erase(id) == 0) {
    return Status::NotFound("session_id '" + id + "' does not name a live session");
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
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    if (now - it->second->last_used_ms() > ttl_ms_) {
      evicted.push_back(it->first);
      it = sessions_.erase(it);
    } else {
      ++it;
    }
  }
  return evicted;
}

}  // namespace vantage::server
