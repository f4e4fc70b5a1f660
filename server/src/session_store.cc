#include "session_store.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <limits>

#include "vantage/wire/conversions.h"
#include "vantage/wire/session_id.h"
#include "vantage/wire/status_mapping.h"

namespace vantage::server {

std::int64_t SessionStore::SystemNowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

SessionStore::SessionStore(std::size_t max_sessions, std::int64_t ttl_ms, Clock clock,
                           StateStore* state, MemoryBudget budget)
    : max_sessions_(max_sessions),
      ttl_ms_(ttl_ms),
      clock_(std::move(clock)),
      state_(state),
      budget_(budget) {}

namespace {
std::string Mib(std::uint64_t bytes) {
  return std::to_string((bytes + (1 << 20) - 1) >> 20) + " MiB";
}
}  // namespace

Status SessionStore::CheckMemory(const Session* session, const Tenant& tenant,
                                 std::uint64_t bytes) const {
  if (session != nullptr && budget_.session > 0 &&
      session->memory_bytes() + bytes > budget_.session) {
    return Status::ResourceExhausted(
               "the session holds " + Mib(session->memory_bytes()) + " and this could add up to " +
               Mib(bytes) + ", over the session limit of " + Mib(budget_.session) +
               " (--max-session-mb); narrow the workspace or send smaller scans")
        .WithSubject("session:max_session_mb");
  }
  std::uint64_t total = reserved_, own = 0;
  for (const auto& [id, other] : sessions_) {
    total += other->memory_bytes();
    if (other->tenant() == tenant.name) own += other->memory_bytes();
  }
  if (budget_.server > 0 && total + bytes > budget_.server) {
    return Status::ResourceExhausted("the server's sessions hold " + Mib(total) +
                                     " and this could add up to " + Mib(bytes) +
                                     ", over its memory budget of " + Mib(budget_.server) +
                                     " (--max-memory-mb); try again after sessions end")
        .WithSubject("server:max_memory_mb");
  }
  const std::uint64_t quota = std::uint64_t(tenant.max_memory_mb) << 20;
  if (quota > 0 && own + bytes > quota) {
    return Status::ResourceExhausted("tenant " + tenant.name + "'s sessions hold " + Mib(own) +
                                     " and this could add up to " + Mib(bytes) +
                                     ", over its quota of " + Mib(quota) + "; end a session first")
        .WithSubject("tenant:" + tenant.name + ":max_memory_mb");
  }
  return Status::Ok();
}

StatusOr<SessionStore::Reservation> SessionStore::Reserve(const Session& session,
                                                          const Tenant& tenant,
                                                          std::uint64_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  VANTAGE_RETURN_IF_ERROR(CheckMemory(&session, tenant, bytes));
  reserved_ += bytes;
  return Reservation(this, bytes);
}

std::uint64_t SessionStore::Available(const Session& session, const Tenant& tenant) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto room = [](std::uint64_t budget, std::uint64_t used) {
    return budget == 0 ? std::numeric_limits<std::uint64_t>::max() / 4
                       : (used >= budget ? 0 : budget - used);
  };
  std::uint64_t total = reserved_, own = 0;
  for (const auto& [id, other] : sessions_) {
    total += other->memory_bytes();
    if (other->tenant() == tenant.name) own += other->memory_bytes();
  }
  return std::min({room(budget_.session, session.memory_bytes()), room(budget_.server, total),
                   room(std::uint64_t(tenant.max_memory_mb) << 20, own)});
}

SessionStore::Reservation::~Reservation() {
  if (store_ == nullptr) return;
  std::lock_guard<std::mutex> lock(store_->mutex_);
  store_->reserved_ -= bytes_;
}

std::uint64_t SessionStore::MemoryInUse() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t total = reserved_;
  for (const auto& [id, session] : sessions_) total += session->memory_bytes();
  return total;
}

Status SessionStore::CheckRoom(const Tenant& tenant, std::uint64_t bytes) const {
  if (sessions_.size() >= max_sessions_) {
    return Status::ResourceExhausted("the server holds its maximum of " +
                                     std::to_string(max_sessions_) +
                                     " sessions; delete one or wait for idle ones to expire")
        .WithSubject("server:max_sessions");
  }
  if (tenant.max_sessions > 0) {
    std::size_t own = 0;
    for (const auto& [id, session] : sessions_) own += session->tenant() == tenant.name ? 1 : 0;
    if (own >= tenant.max_sessions) {
      return Status::ResourceExhausted("tenant " + tenant.name + " holds its quota of " +
                                       std::to_string(tenant.max_sessions) +
                                       " sessions; delete one first")
          .WithSubject("tenant:" + tenant.name + ":max_sessions");
    }
  }
  return CheckMemory(nullptr, tenant, bytes);
}

Status SessionStore::CheckRoomFor(const SessionConfig& config, const Tenant& tenant) const {
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config.model));
  std::lock_guard<std::mutex> lock(mutex_);
  return CheckRoom(tenant,
                   Session::FixedBytes(config) + PartialModel::SnapshotBytesFor(config.model));
}

StatusOr<std::shared_ptr<Session>> SessionStore::Create(const SessionConfig& config,
                                                        const std::string& requested_id,
                                                        const Tenant& tenant) {
  VANTAGE_RETURN_IF_ERROR(ValidateSessionConfig(config));
  VANTAGE_RETURN_IF_ERROR(CheckRoomFor(config, tenant));
  StatusOr<PlanningSession> planning = PlanningSession::Create(config);
  if (!planning.ok()) return planning.status();
  return Create(std::move(*planning), requested_id, tenant);
}

StatusOr<std::shared_ptr<Session>> SessionStore::Create(PlanningSession planning,
                                                        const std::string& requested_id,
                                                        const Tenant& tenant) {
  if (!requested_id.empty() && !wire::IsSessionId(requested_id)) {
    return Status::InvalidArgument("session_id must be 32 lower-case hex digits, got '" +
                                   wire::Bounded(requested_id) + "'");
  }
  std::string id = requested_id.empty() ? wire::NewSessionId() : requested_id;
  const std::uint64_t bytes = Session::FixedBytes(planning.config()) + planning.MemoryBytes();
  {
    // Checked before the files are written; checked again when the session is entered.
    std::lock_guard<std::mutex> lock(mutex_);
    VANTAGE_RETURN_IF_ERROR(CheckRoom(tenant, bytes));
    if (sessions_.count(id) > 0) return Status::AlreadyExists("session_id '" + id + "' is taken");
  }
  const std::int64_t now = clock_();
  std::shared_ptr<SessionFiles> files;
  if (state_ != nullptr) {
    state::SessionRecord record;
    record.set_session_id(id);
    wire::ToProto(planning.config(), record.mutable_config());
    record.set_created_unix_ms(now);
    record.set_tenant(tenant.name);
    if (planning.model().HasMeasurements()) {
      // A session that starts with a model (an import) starts with it as its snapshot.
      StatusOr<std::shared_ptr<SessionFiles>> created = state_->Create(record);
      if (!created.ok()) return created.status();
      files = std::move(*created);
      const Status snapshot = files->Compact(planning.model(), planning.navigation_map(), 0, 0);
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
  auto session = std::make_shared<Session>(id, std::move(planning), now, files, 0, tenant.name);
  std::lock_guard<std::mutex> lock(mutex_);
  Status room = CheckRoom(tenant, bytes);  // filled meanwhile?
  if (room.ok() && sessions_.count(id) > 0) {
    room = Status::AlreadyExists("session_id '" + id + "' is taken");
  }
  if (!room.ok()) {
    if (files) files->Remove(false);
    return room;
  }
  sessions_.emplace(std::move(id), session);
  return session;
}

void SessionStore::Adopt(std::shared_ptr<Session> session) {
  std::lock_guard<std::mutex> lock(mutex_);
  sessions_[session->id()] = std::move(session);
}

namespace {
Status NoSuchSession(const std::string& id) {
  return Status::NotFound("session_id '" + wire::Bounded(id) + "' does not name a live session");
}
}  // namespace

StatusOr<std::shared_ptr<Session>> SessionStore::Get(const std::string& id, const Tenant& tenant) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(id);
  if (it == sessions_.end() || !tenant.Reaches(it->second->tenant())) return NoSuchSession(id);
  it->second->Touch(clock_());
  return it->second;
}

Status SessionStore::Delete(const std::string& id, const Tenant& tenant) {
  std::shared_ptr<Session> session;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end() || !tenant.Reaches(it->second->tenant())) return NoSuchSession(id);
    session = std::move(it->second);
    sessions_.erase(it);
  }
  if (session->files() != nullptr) {
    const Session::WriteAccess quiet = session->Write();  // no call of it is writing meanwhile
    session->files()->Remove(false);
  }
  if (session.use_count() == 1) {
    // glibc keeps freed memory for reuse; an ended session's octree goes back to the system.
    session.reset();
    malloc_trim(0);
  }
  return Status::Ok();
}

std::vector<std::shared_ptr<Session>> SessionStore::List(const Tenant& tenant) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<Session>> sessions;
  for (const auto& [id, session] : sessions_) {
    if (tenant.Reaches(session->tenant())) sessions.push_back(session);
  }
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
  if (!gone.empty()) {
    gone.clear();
    malloc_trim(0);
  }
  return evicted;
}

}  // namespace vantage::server
