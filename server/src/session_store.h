// The server's sessions: one planning session each, behind its own reader/writer lock, reached
// through scoped accessors.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "security/auth.h"
#include "state/state_store.h"
#include "vantage/session.h"

namespace vantage::server {

// A value reached with a lock held for as long as the accessor lives.
template <typename Lock, typename Value>
class Locked {
 public:
  Locked(std::shared_mutex& mutex, Value* value) : lock_(mutex), value_(value) {}
  Value* operator->() const { return value_; }
  Value& operator*() const { return *value_; }
  // Lets go of the lock before the accessor ends (a plan done reading the model); the value must
  // not be reached through it again.
  void Unlock() { lock_.unlock(); }

 private:
  Lock lock_;
  Value* value_;
};

// What the browser view shows of a session besides its model: the scans' poses in order, and the
// last plan's ranked views (kept small: poses and numbers, at most kMaxViewerScans scans).
struct ViewerScan {
  Pose sensor_pose = Pose::Identity();
  std::uint64_t points = 0;
  std::uint64_t occupied = 0;  // the workspace's occupied voxels after it
  std::uint64_t unknown = 0;
};
struct ViewerPlan {
  std::uint64_t after_scans = 0;
  std::vector<std::pair<Pose, double>> views;  // sensor pose and score, best first
};
struct ViewerHistory {
  std::vector<ViewerScan> scans;  // the first kMaxViewerScans
  std::uint64_t total_scans = 0;  // every scan the model holds (a restored session's too)
  ViewerScan last;                // the latest, past the cap too
  ViewerPlan plan;
};

class Session {
 public:
  static constexpr std::size_t kMaxViewerScans = 4096;

  using ReadAccess = Locked<std::shared_lock<std::shared_mutex>, const PlanningSession>;
  using WriteAccess = Locked<std::unique_lock<std::shared_mutex>, PlanningSession>;

  Session(std::string id, PlanningSession planning, std::int64_t now_ms,
          std::shared_ptr<SessionFiles> files = nullptr, std::uint64_t last_sequence = 0,
          std::string tenant = "")
      : id_(std::move(id)),
        tenant_(std::move(tenant)),
        config_(planning.config()),
        planning_(std::move(planning)),
        created_ms_(now_ms),
        last_used_ms_(now_ms),
        files_(std::move(files)),
        last_sequence_(last_sequence),
        fixed_bytes_(FixedBytes(config_)),
        memory_bytes_(fixed_bytes_ + planning_.MemoryBytes()) {
    history_.total_scans = planning_.model().scans_integrated();
  }

  // What a session holds besides its octree: the sensor's rays and the session itself.
  static std::uint64_t FixedBytes(const SessionConfig& config) {
    return std::uint64_t(config.sensor.width) * std::uint64_t(config.sensor.height) * sizeof(Vec3) +
           sizeof(Session) + 4096;
  }

  const std::string& id() const { return id_; }
  // The tenant that created it (empty without an auth file).
  const std::string& tenant() const { return tenant_; }
  // Fixed at creation: read without the lock.
  const SessionConfig& config() const { return config_; }
  // Readers (planning, export, voxels) share the session and see a consistent model; a writer
  // (integration) has it to itself.
  ReadAccess Read() const { return ReadAccess(mutex_, &planning_); }
  WriteAccess Write() { return WriteAccess(mutex_, &planning_); }

  std::int64_t created_ms() const { return created_ms_; }
  std::int64_t last_used_ms() const { return last_used_ms_.load(); }
  void Touch(std::int64_t now_ms) { last_used_ms_ = now_ms; }

  // The session's files in the state directory; null without one.
  SessionFiles* files() const { return files_.get(); }
  // The highest IntegrateScan sequence integrated (under the write lock).
  std::uint64_t last_sequence() const { return last_sequence_; }
  void set_last_sequence(std::uint64_t sequence) { last_sequence_ = sequence; }
  // The memory accounted to the session: fixed, and its octree as of the last scan.
  std::uint64_t memory_bytes() const { return memory_bytes_.load(); }
  // Its octree's part of that.
  std::uint64_t model_bytes() const { return memory_bytes_.load() - fixed_bytes_; }
  // After its model changed (under the write lock).
  void UpdateMemory(std::size_t model_bytes) { memory_bytes_ = fixed_bytes_ + model_bytes; }
  // The scan warnings of its IntegrateScan calls, by code: counted under the write lock, read
  // under the read lock.
  void CountWarnings(const std::vector<ScanWarning>& warnings) {
    for (const ScanWarning& warning : warnings) ++warning_counts_[warning.code];
  }
  const std::map<ScanWarningCode, std::uint64_t>& warning_counts() const { return warning_counts_; }
  // The model's stats after its last scan, for the next scan's change by class (under the write
  // lock; none before this server's first scan of it).
  // The model's stats as of its last scan: those kept, else made now from `planning` (its own).
  const ModelStats& StatsAfterLastScan(const PlanningSession& planning) {
    if (!stats_after_last_scan_) stats_after_last_scan_ = planning.model().Stats();
    return *stats_after_last_scan_;
  }
  void set_stats_after_last_scan(const ModelStats& stats) { stats_after_last_scan_ = stats; }
  // The viewer's history: written by scans and plans, read by the HTTP listener (own lock).
  void RecordScan(const ViewerScan& scan) {
    std::lock_guard<std::mutex> lock(history_mutex_);
    if (history_.scans.size() < kMaxViewerScans) history_.scans.push_back(scan);
    ++history_.total_scans;
    history_.last = scan;
  }
  void RecordPlan(ViewerPlan plan) {
    std::lock_guard<std::mutex> lock(history_mutex_);
    history_.plan = std::move(plan);
  }
  ViewerHistory history() const {
    std::lock_guard<std::mutex> lock(history_mutex_);
    return history_;
  }

 private:
  const std::string id_;
  const std::string tenant_;
  const SessionConfig config_;
  mutable std::shared_mutex mutex_;
  PlanningSession planning_;
  const std::int64_t created_ms_;
  std::atomic<std::int64_t> last_used_ms_;
  std::shared_ptr<SessionFiles> files_;
  std::uint64_t last_sequence_;
  const std::uint64_t fixed_bytes_;
  std::atomic<std::uint64_t> memory_bytes_;
  std::map<ScanWarningCode, std::uint64_t> warning_counts_;
  std::optional<ModelStats> stats_after_last_scan_;
  mutable std::mutex history_mutex_;
  ViewerHistory history_;
};

// Memory budgets, in bytes; 0: none.
struct MemoryBudget {
  std::uint64_t server = 0;   // every session together
  std::uint64_t session = 0;  // one session
};

class SessionStore {
 public:
  using Clock = std::function<std::int64_t()>;  // milliseconds
  static std::int64_t SystemNowMs();

  // ttl_ms <= 0: sessions never expire. With a state store, sessions live in its directory too.
  SessionStore(std::size_t max_sessions, std::int64_t ttl_ms, Clock clock = SystemNowMs,
               StateStore* state = nullptr, MemoryBudget budget = {});

  // Memory set aside for work in progress (a scan's growth) until it is accounted to its session.
  class Reservation {
   public:
    Reservation(SessionStore* store, std::uint64_t bytes) : store_(store), bytes_(bytes) {}
    Reservation(Reservation&& other) noexcept
        : store_(std::exchange(other.store_, nullptr)), bytes_(other.bytes_) {}
    Reservation& operator=(Reservation&&) = delete;
    ~Reservation();

   private:
    SessionStore* store_;
    std::uint64_t bytes_;
  };
  // Sets `bytes` aside for `session` (of `tenant`), or resource_exhausted when that would pass
  // the server's budget, the session's or the tenant's quota; the message says which and by how
  // much.
  StatusOr<Reservation> Reserve(const Session& session, const Tenant& tenant, std::uint64_t bytes);
  // What Reserve could still set aside for `session` of `tenant` now (the least room left under
  // the server's budget, the session's and the tenant's quota).
  std::uint64_t Available(const Session& session, const Tenant& tenant) const;
  // Every session's accounted memory and what is reserved.
  std::uint64_t MemoryInUse() const;
  const MemoryBudget& budget() const { return budget_; }

  // Every call names its caller: a session belongs to the tenant that created it, and for any
  // other (admins excepted) it does not exist, the same not_found as for an unknown id.
  //
  // resource_exhausted when max_sessions are live, or the tenant's own quota; invalid_argument for
  // a bad config or a requested id that is not 32 lower-case hex digits; already_exists for a
  // taken one. An empty requested id: a new random one.
  StatusOr<std::shared_ptr<Session>> Create(const SessionConfig& config,
                                            const std::string& requested_id = "",
                                            const Tenant& tenant = {});
  // The same for a session whose model is given (an imported one).
  StatusOr<std::shared_ptr<Session>> Create(PlanningSession planning,
                                            const std::string& requested_id = "",
                                            const Tenant& tenant = {});
  // A session restored from the state directory (above max_sessions if need be).
  void Adopt(std::shared_ptr<Session> session);
  // not_found for an unknown id (or another tenant's); marks the session used.
  StatusOr<std::shared_ptr<Session>> Get(const std::string& id, const Tenant& tenant = {});
  Status Delete(const std::string& id, const Tenant& tenant = {});
  // The tenant's sessions (an admin's: all).
  std::vector<std::shared_ptr<Session>> List(const Tenant& tenant = {}) const;
  std::size_t size() const;
  // Removes the sessions idle for longer than the ttl; returns their ids.
  std::vector<std::string> EvictIdle();

  std::int64_t now_ms() const { return clock_(); }

  // resource_exhausted when `tenant` has no room for a session of `config` before its model holds
  // anything: its fixed bytes and the snapshot of its workspace, made with it. Checked before the
  // session is made (and again when it is entered).
  Status CheckRoomFor(const SessionConfig& config, const Tenant& tenant) const;

 private:
  // resource_exhausted when there is no room for one more session of `tenant` that holds `bytes`
  // (mutex_ held).
  Status CheckRoom(const Tenant& tenant, std::uint64_t bytes) const;
  // The same for `bytes` more memory (mutex_ held).
  Status CheckMemory(const Session* session, const Tenant& tenant, std::uint64_t bytes) const;

  const std::size_t max_sessions_;
  const std::int64_t ttl_ms_;
  const Clock clock_;
  StateStore* const state_;
  const MemoryBudget budget_;
  std::uint64_t reserved_ = 0;  // under mutex_
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
};

}  // namespace vantage::server
