#include "session_store.h"

#include <cstdio>
#include <random>

namespace vantage::server {

Status ValidateSessionSettings(const SessionSettings& settings) {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(settings.model));
  VANTAGE_RETURN_IF_ERROR(ValidateSensorConfig(settings.sensor));
  return ValidateFreeFlyerConfig(settings.robot);
}

double Session::FirstBestScore(const std::string& metric, double current_best) {
  std::lock_guard<std::mutex> lock(first_best_mutex_);
  return first_best_score_.emplace(metric, current_best).first->second;
}

std::int64_t SessionStore::SystemNowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string NewSessionId() {
  std::random_device device;  // the kernel's CSPRNG on Linux
  char text[33];
  std::uint32_t words[4];
  for (std::uint32_t& word : words) word = device();
  std::snprintf(text, sizeof(text), "%08x%08x%08x%08x", words[0], words[1], words[2], words[3]);
  return text;
}

bool IsSessionId(const std::string& text) {
  return text.size() == 32 && text.find_first_not_of("0123456789abcdef") == std::string::npos;
}

SessionStore::SessionStore(std::size_t max_sessions, std::int64_t ttl_ms, Clock clock)
    : max_sessions_(max_sessions), ttl_ms_(ttl_ms), clock_(std::move(clock)) {}

StatusOr<std::shared_ptr<Session>> SessionStore::Create(const SessionSettings& settings,
                                                        const std::string& requested_id) {
  if (!requested_id.empty() && !IsSessionId(requested_id)) {
    return Status::InvalidArgument("session_id must be 32 lower-case hex digits, got '" +
                                   requested_id + "'");
  }
  VANTAGE_RETURN_IF_ERROR(ValidateSessionSettings(settings));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (sessions_.size() >= max_sessions_) {
      return Status::ResourceExhausted("the server holds its maximum of " +
                                       std::to_string(max_sessions_) +
                                       " sessions; delete one or wait for idle ones to expire");
    }
  }
  StatusOr<PartialModel> model = PartialModel::Create(settings.model);
  if (!model.ok()) return model.status();
  std::string id = requested_id.empty() ? NewSessionId() : requested_id;
  auto session = std::make_shared<Session>(id, settings, std::move(*model), clock_());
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
  it->second->last_used_ms = clock_();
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
    if (now - it->second->last_used_ms.load() > ttl_ms_) {
      evicted.push_back(it->first);
      it = sessions_.erase(it);
    } else {
      ++it;
    }
  }
  return evicted;
}

}  // namespace vantage::server
