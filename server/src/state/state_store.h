// The state directory: every session's configuration, a snapshot of its model with full
// probabilities, and a journal of the scans accepted since, so that a restart (after a crash, or a
// lost replica) brings every session back as it was.
//
//   DIR/FORMAT                        "vantage-state 1": a newer format is refused, never misread
//   DIR/sessions/<id>/session.pb      state::v1::SessionRecord (config, times, planner state)
//   DIR/sessions/<id>/snapshot-<g>.ot the model at the last compaction (none while g is 0)
//   DIR/sessions/<id>/journal-<g>     records since: u32 length, u32 crc32 (of the rest), u8 codec
//                                     (0 raw, 1 zstd), an IntegrateScanRequest as received
//   DIR/quarantine/<id>.<time>        sessions that could not be read back
//   DIR/evicted/<id>                  evicted sessions, kept when so configured
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "metrics/server_metrics.h"
#include "state/journal.h"
#include "vantage/partial_model.h"
#include "vantage/state/v1/state.pb.h"
#include "vantage/status.h"

namespace vantage::server {

namespace state = ::vantage::state::v1;

enum class FsyncPolicy {
  kAlways,    // a record is on disk before its scan is acknowledged
  kInterval,  // the journals are flushed to disk every second
  kNever,     // the kernel writes them back when it will
};
StatusOr<FsyncPolicy> FsyncPolicyFromName(const std::string& name);
const char* FsyncPolicyName(FsyncPolicy policy);

struct StateOptions {
  std::string dir;
  FsyncPolicy fsync = FsyncPolicy::kAlways;
  JournalCodec codec = JournalCodec::kRaw;
  std::uint64_t compact_records = 8;           // a snapshot after this many journal records
  std::uint64_t compact_bytes = 256ull << 20;  // or this many journal bytes
  bool keep_evicted = false;                   // evicted sessions' files go to DIR/evicted
  StateMetrics* metrics = nullptr;             // what the files' work is counted in; null: none
};

// One session's files. Calls come with the session's write lock held (Flush excepted).
class SessionFiles {
 public:
  SessionFiles(std::string dir, state::SessionRecord record, int journal_fd,
               std::uint64_t journal_bytes, std::uint64_t journal_records,
               const StateOptions& options);
  ~SessionFiles();
  SessionFiles(const SessionFiles&) = delete;
  SessionFiles& operator=(const SessionFiles&) = delete;

  state::SessionRecord record() const;
  const std::string& dir() const { return dir_; }

  // Appends a scan's record; with fsync always it is on disk when this returns OK. On an error
  // nothing is appended (the journal is cut back) and the status names the cause.
  Status Append(const std::string& request);
  bool NeedsCompaction() const;
  // A snapshot of `model` (holding `scans` scans, the last numbered `sequence`), then a fresh
  // journal; each file written atomically (temp, fsync, rename, fsync of the folder).
  Status Compact(const PartialModel& model, const PartialModel* navigation, std::uint64_t scans,
                 std::uint64_t sequence);
  // Changes the record (the planner state changed) and writes it atomically if it changed.
  Status Update(const std::function<void(state::SessionRecord*)>& change);
  // Flushes the journal to disk if anything was appended since (fsync interval).
  void Flush();
  // The session is gone: its files too (moved to DIR/evicted/ with `keep`).
  void Remove(bool keep);

 private:
  // The fsync begun at `start`, in the metrics.
  void ObserveFsync(std::chrono::steady_clock::time_point start) const;

  std::string dir_;
  state::SessionRecord record_;
  int journal_fd_ = -1;
  std::uint64_t journal_bytes_ = 0;
  std::uint64_t journal_records_ = 0;
  const StateOptions options_;
  mutable std::mutex record_mutex_;  // record_, against concurrent plans' updates
  std::mutex flush_mutex_;           // the journal's descriptor, against the flusher
  bool dirty_ = false;
};

// A session found in the state directory at start.
struct FoundSession {
  std::shared_ptr<SessionFiles> files;
  std::string snapshot;              // the .ot file; empty without one
  std::string navigation_snapshot;   // the navigation map's .ot file; empty without one
  std::vector<std::string> records;  // the journal's scans since, in order
};

class StateStore {
 public:
  // Opens (or starts) the state directory; a missing or unwritable folder, or one of a newer
  // format, is an error that says so.
  static StatusOr<std::unique_ptr<StateStore>> Open(const StateOptions& options);
  ~StateStore();

  const StateOptions& options() const { return options_; }

  // The files of a new session: its record and an empty journal, on disk before this returns.
  StatusOr<std::shared_ptr<SessionFiles>> Create(const state::SessionRecord& record);
  // Every session of the directory. One that cannot be read (a corrupt record, snapshot or journal
  // record, a missing file) is moved to DIR/quarantine/ with a log line; a torn or corrupt last
  // journal record (never acknowledged) is dropped with a log line, the journal cut back.
  std::vector<FoundSession> Recover();
  // Moves a session that could not be restored (a record that does not replay) to quarantine.
  void Quarantine(const std::string& session_dir, const std::string& why);

 private:
  explicit StateStore(StateOptions options);
  void FlusherLoop();

  StateOptions options_;
  std::mutex mutex_;
  std::vector<std::weak_ptr<SessionFiles>> live_;  // for the flusher
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread flusher_;
};

}  // namespace vantage::server
