#include "state/state_store.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "state/file_io.h"
#include "state/session_files.h"

namespace vantage::server {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "vantage-state 1\n";
constexpr int kFormatVersion = 1;

// In the reading of a session folder below, a status's message is the reason to quarantine the
// folder (its code is not looked at).

// session.pb, if it parses and names the folder's session.
StatusOr<state::SessionRecord> ReadSessionRecord(const fs::path& dir) {
  StatusOr<std::string> bytes = ReadFile(dir.string() + "/" + kRecordFile);
  state::SessionRecord record;
  if (!bytes.ok() || !record.ParseFromString(*bytes) ||
      record.session_id() != dir.filename().string()) {
    return bytes.ok() ? Status::Internal("session.pb does not parse") : bytes.status();
  }
  return record;
}

// A snapshot file, checked against the size and checksum session.pb names for it.
StatusOr<std::string> ReadCheckedFile(const std::string& dir, const std::string& what,
                                      const std::string& name, std::uint64_t bytes,
                                      std::uint32_t crc) {
  StatusOr<std::string> snapshot = ReadFile(dir + "/" + name);
  if (!snapshot.ok()) return snapshot.status();
  if (snapshot->size() != bytes || Crc32(snapshot->data(), snapshot->size()) != crc) {
    return Status::Internal("the " + what + " " + name +
                            " is damaged (its size or checksum differs from session.pb's)");
  }
  return snapshot;
}

// The record's snapshot; empty at generation 0.
StatusOr<std::string> ReadSnapshot(const std::string& dir, const state::SessionRecord& record) {
  if (record.generation() == 0) return std::string();
  return ReadCheckedFile(dir, "snapshot", SnapshotName(record.generation()),
                         record.snapshot_bytes(), record.snapshot_crc32());
}

// The navigation map's snapshot, when the record names one.
StatusOr<std::string> ReadNavigationSnapshot(const std::string& dir,
                                             const state::SessionRecord& record) {
  if (record.generation() == 0 || record.navigation_bytes() == 0) return std::string();
  return ReadCheckedFile(dir, "navigation snapshot", NavigationSnapshotName(record.generation()),
                         record.navigation_bytes(), record.navigation_crc32());
}

// The journal's good records. A torn last record was never acknowledged: it is dropped, and cut
// off the file so that appends follow the good ones.
StatusOr<JournalContents> ReadJournalFile(const std::string& path, const std::string& session_id) {
  StatusOr<std::string> journal = ReadFile(path);
  if (!journal.ok()) return journal.status();
  JournalContents contents = ReadJournal(*journal);
  if (contents.corrupt) return Status::Internal("the journal is damaged: " + contents.error);
  if (contents.torn_tail) {
    spdlog::warn(
        "state directory: session {}: dropped the journal's last record ({}); it was "
        "never acknowledged",
        session_id, contents.error);
    if (::truncate(path.c_str(), off_t(contents.clean_end)) != 0) {
      return Status::Internal(std::string("cannot cut back the journal: ") + std::strerror(errno));
    }
  }
  return contents;
}

// Leftovers of an interrupted compaction: files of other generations.
void RemoveOtherGenerations(const fs::path& dir, std::uint64_t generation) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name != kRecordFile && name != JournalName(generation) &&
        name != SnapshotName(generation) && name != NavigationSnapshotName(generation)) {
      fs::remove(entry.path(), error);
    }
  }
}

// One session folder read back, its journal open for appending; or why it must be put aside.
StatusOr<FoundSession> RecoverSession(const fs::path& dir, const StateOptions& options) {
  const std::string path = dir.string();
  StatusOr<state::SessionRecord> record = ReadSessionRecord(dir);
  if (!record.ok()) return record.status();
  FoundSession session;
  StatusOr<std::string> snapshot = ReadSnapshot(path, *record);
  if (!snapshot.ok()) return snapshot.status();
  session.snapshot = std::move(*snapshot);
  StatusOr<std::string> navigation = ReadNavigationSnapshot(path, *record);
  if (!navigation.ok()) return navigation.status();
  session.navigation_snapshot = std::move(*navigation);
  const std::string journal_path = path + "/" + JournalName(record->generation());
  StatusOr<JournalContents> contents = ReadJournalFile(journal_path, record->session_id());
  if (!contents.ok()) return contents.status();
  RemoveOtherGenerations(dir, record->generation());
  StatusOr<int> fd = OpenJournal(journal_path);
  if (!fd.ok()) return fd.status();
  session.files = std::make_shared<SessionFiles>(path, *record, *fd, contents->clean_end,
                                                 contents->records.size(), options);
  session.records = std::move(contents->records);
  return session;
}

}  // namespace

StatusOr<FsyncPolicy> FsyncPolicyFromName(const std::string& name) {
  if (name == "always") return FsyncPolicy::kAlways;
  if (name == "interval") return FsyncPolicy::kInterval;
  if (name == "never") return FsyncPolicy::kNever;
  return Status::InvalidArgument("fsync must be one of: always, interval, never; got '" + name +
                                 "'");
}

const char* FsyncPolicyName(FsyncPolicy policy) {
  switch (policy) {
    case FsyncPolicy::kAlways:
      return "always";
    case FsyncPolicy::kInterval:
      return "interval";
    case FsyncPolicy::kNever:
      return "never";
  }
  return "invalid";
}

StateStore::StateStore(StateOptions options) : options_(std::move(options)) {
  if (options_.fsync == FsyncPolicy::kInterval) flusher_ = std::thread([this] { FlusherLoop(); });
}

StateStore::~StateStore() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (flusher_.joinable()) flusher_.join();
  // Whatever was appended reaches the disk at an orderly stop.
  for (const std::weak_ptr<SessionFiles>& weak : live_) {
    if (std::shared_ptr<SessionFiles> files = weak.lock()) files->Flush();
  }
}

void StateStore::FlusherLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; })) {
    std::vector<std::shared_ptr<SessionFiles>> files;
    for (auto it = live_.begin(); it != live_.end();) {
      if (std::shared_ptr<SessionFiles> alive = it->lock()) {
        files.push_back(std::move(alive));
        ++it;
      } else {
        it = live_.erase(it);
      }
    }
    lock.unlock();
    for (const std::shared_ptr<SessionFiles>& file : files) file->Flush();
    lock.lock();
  }
}

StatusOr<std::unique_ptr<StateStore>> StateStore::Open(const StateOptions& options) {
  std::error_code error;
  fs::create_directories(fs::path(options.dir) / "sessions", error);
  if (error) {
    return Status::FailedPrecondition("state directory " + options.dir +
                                      " cannot be created: " + error.message());
  }
  const std::string format_path = options.dir + "/FORMAT";
  StatusOr<std::string> format = ReadFile(format_path);
  if (format.ok()) {
    int version = 0;
    if (std::sscanf(format->c_str(), "vantage-state %d", &version) != 1) {
      return Status::FailedPrecondition("state directory " + options.dir +
                                        ": FORMAT is not a Vantage state format");
    }
    if (version > kFormatVersion) {
      return Status::FailedPrecondition(
          "state directory " + options.dir + " was written in format " + std::to_string(version) +
          " by a newer Vantage; this server reads format " + std::to_string(kFormatVersion) +
          " and leaves the directory as it is");
    }
  } else {
    VANTAGE_RETURN_IF_ERROR(WriteAtomically(options.dir, "FORMAT", kFormat));
  }
  // A probe write, so that a folder that may not be written says so at start.
  VANTAGE_RETURN_IF_ERROR(WriteAtomically(options.dir, ".probe", "ok\n"));
  ::unlink((options.dir + "/.probe").c_str());
  return std::unique_ptr<StateStore>(new StateStore(options));
}

StatusOr<std::shared_ptr<SessionFiles>> StateStore::Create(const state::SessionRecord& record) {
  const std::string dir = options_.dir + "/sessions/" + record.session_id();
  std::error_code error;
  fs::remove_all(dir, error);  // a stale folder of an id given out again
  if (!fs::create_directory(dir, error)) {
    return IoError("create " + dir, error ? error.value() : EEXIST);
  }
  Status status = WriteSessionRecord(dir, record);
  StatusOr<int> fd = status.ok() ? OpenJournal(dir + "/" + JournalName(record.generation()))
                                 : StatusOr<int>(status);
  if (status.ok() && !fd.ok()) status = fd.status();
  if (status.ok()) status = SyncFolder(dir);
  if (status.ok()) status = SyncFolder(options_.dir + "/sessions");
  if (!status.ok()) {
    if (fd.ok()) ::close(*fd);
    fs::remove_all(dir, error);
    return status;
  }
  auto files = std::make_shared<SessionFiles>(dir, record, *fd, 0, 0, options_);
  std::lock_guard<std::mutex> lock(mutex_);
  live_.push_back(files);
  return files;
}

void StateStore::Quarantine(const std::string& session_dir, const std::string& why) {
  if (options_.metrics != nullptr) options_.metrics->quarantined.Add();
  const fs::path dir(session_dir);
  const fs::path target =
      fs::path(options_.dir) / "quarantine" /
      (dir.filename().string() + "." +
       std::to_string(std::chrono::system_clock::now().time_since_epoch().count()));
  std::error_code error;
  fs::create_directories(target.parent_path(), error);
  fs::rename(dir, target, error);
  spdlog::error("state directory: session {} put aside in {}: {}", dir.filename().string(),
                target.string(), why);
}

std::vector<FoundSession> StateStore::Recover() {
  std::vector<FoundSession> found;
  std::error_code error;
  std::vector<fs::path> dirs;
  for (const fs::directory_entry& entry :
       fs::directory_iterator(fs::path(options_.dir) / "sessions", error)) {
    if (entry.is_directory()) dirs.push_back(entry.path());
  }
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& dir : dirs) {
    StatusOr<FoundSession> session = RecoverSession(dir, options_);
    if (!session.ok()) {
      Quarantine(dir.string(), session.status().message());
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      live_.push_back(session->files);
    }
    found.push_back(std::move(*session));
  }
  return found;
}

}  // namespace vantage::server
