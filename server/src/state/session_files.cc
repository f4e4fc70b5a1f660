#include "state/session_files.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <utility>

#include "state/file_io.h"
#include "state/journal.h"

namespace vantage::server {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string JournalName(std::uint64_t generation) {
  return "journal-" + std::to_string(generation);
}
std::string SnapshotName(std::uint64_t generation) {
  return "snapshot-" + std::to_string(generation) + ".ot";
}

std::string NavigationSnapshotName(std::uint64_t generation) {
  return "navigation-" + std::to_string(generation) + ".ot";
}

StatusOr<int> OpenJournal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return IoError("open " + path, errno);
  return fd;
}

Status WriteSessionRecord(const std::string& dir, const state::SessionRecord& record) {
  return WriteAtomically(dir, kRecordFile, record.SerializeAsString());
}

SessionFiles::SessionFiles(std::string dir, state::SessionRecord record, int journal_fd,
                           std::uint64_t journal_bytes, std::uint64_t journal_records,
                           const StateOptions& options)
    : dir_(std::move(dir)),
      record_(std::move(record)),
      journal_fd_(journal_fd),
      journal_bytes_(journal_bytes),
      journal_records_(journal_records),
      options_(options) {}

state::SessionRecord SessionFiles::record() const {
  std::lock_guard<std::mutex> lock(record_mutex_);
  return record_;
}

SessionFiles::~SessionFiles() {
  if (journal_fd_ >= 0) ::close(journal_fd_);
}

Status SessionFiles::Append(const std::string& request) {
  const std::string record = FrameRecord(request, options_.codec);
  std::lock_guard<std::mutex> lock(flush_mutex_);
  if (journal_fd_ < 0) return Status::Internal("state directory: the session's journal is closed");
  const Status written = WriteAll(journal_fd_, record, "append to " + dir_ + "/journal");
  if (!written.ok()) {
    // Nothing half-written stays behind: the record was never acknowledged.
    if (::ftruncate(journal_fd_, off_t(journal_bytes_)) != 0) {
      spdlog::error("state directory: cannot cut back {}/journal: {}", dir_, std::strerror(errno));
    }
    return written;
  }
  if (options_.fsync == FsyncPolicy::kAlways) {
    const auto start = std::chrono::steady_clock::now();
    if (::fdatasync(journal_fd_) != 0) {
      const int error = errno;
      (void)::ftruncate(journal_fd_, off_t(journal_bytes_));
      return IoError("fsync " + dir_ + "/journal", error);
    }
    ObserveFsync(start);
  }
  if (options_.metrics != nullptr) {
    options_.metrics->journal_writes.Add();
    options_.metrics->journal_bytes.Add(record.size());
  }
  dirty_ = options_.fsync == FsyncPolicy::kInterval;
  journal_bytes_ += record.size();
  ++journal_records_;
  return Status::Ok();
}

bool SessionFiles::NeedsCompaction() const {
  return journal_records_ >= options_.compact_records || journal_bytes_ >= options_.compact_bytes;
}

Status SessionFiles::Compact(const PartialModel& model, const PartialModel* navigation,
                             std::uint64_t scans, std::uint64_t sequence) {
  std::lock_guard<std::mutex> record_lock(record_mutex_);
  const std::uint64_t generation = record_.generation() + 1;
  std::ostringstream snapshot;
  VANTAGE_RETURN_IF_ERROR(model.Save(snapshot, ModelFormat::kFull));
  const std::string bytes = std::move(snapshot).str();
  VANTAGE_RETURN_IF_ERROR(WriteAtomically(dir_, SnapshotName(generation), bytes));
  std::string navigation_bytes;
  if (navigation != nullptr) {
    std::ostringstream map;
    VANTAGE_RETURN_IF_ERROR(navigation->Save(map, ModelFormat::kFull));
    navigation_bytes = std::move(map).str();
    VANTAGE_RETURN_IF_ERROR(
        WriteAtomically(dir_, NavigationSnapshotName(generation), navigation_bytes));
  }
  // The new journal exists (empty) before the record names it.
  StatusOr<int> fd = OpenJournal(dir_ + "/" + JournalName(generation));
  if (!fd.ok()) return fd.status();
  state::SessionRecord record = record_;
  record.set_generation(generation);
  record.set_snapshot_scans(scans);
  record.set_snapshot_sequence(sequence);
  record.set_snapshot_bytes(bytes.size());
  record.set_snapshot_crc32(Crc32(bytes.data(), bytes.size()));
  record.set_navigation_bytes(navigation_bytes.size());
  record.set_navigation_crc32(Crc32(navigation_bytes.data(), navigation_bytes.size()));
  const Status updated = WriteSessionRecord(dir_, record);
  if (!updated.ok()) {
    ::close(*fd);
    return updated;
  }
  // From here on the new generation is the one: the old files go.
  std::lock_guard<std::mutex> lock(flush_mutex_);
  ::close(journal_fd_);
  journal_fd_ = *fd;
  journal_bytes_ = journal_records_ = 0;
  dirty_ = false;
  ::unlink((dir_ + "/" + JournalName(record_.generation())).c_str());
  if (record_.generation() > 0) {
    ::unlink((dir_ + "/" + SnapshotName(record_.generation())).c_str());
    ::unlink((dir_ + "/" + NavigationSnapshotName(record_.generation())).c_str());
  }
  record_ = std::move(record);
  if (options_.metrics != nullptr) options_.metrics->compactions.Add();
  return Status::Ok();
}

void SessionFiles::ObserveFsync(std::chrono::steady_clock::time_point start) const {
  if (options_.metrics == nullptr) return;
  options_.metrics->fsync_seconds.Observe(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

Status SessionFiles::Update(const std::function<void(state::SessionRecord*)>& change) {
  std::lock_guard<std::mutex> lock(record_mutex_);
  state::SessionRecord record = record_;
  change(&record);
  if (record.SerializeAsString() == record_.SerializeAsString()) return Status::Ok();
  VANTAGE_RETURN_IF_ERROR(WriteSessionRecord(dir_, record));
  record_ = std::move(record);
  return Status::Ok();
}

void SessionFiles::Flush() {
  std::lock_guard<std::mutex> lock(flush_mutex_);
  if (!dirty_ || journal_fd_ < 0) return;
  const auto start = std::chrono::steady_clock::now();
  if (::fdatasync(journal_fd_) != 0) {
    spdlog::error("state directory: fsync of {}/journal failed: {}", dir_, std::strerror(errno));
  } else {
    ObserveFsync(start);
  }
  dirty_ = false;
}

void SessionFiles::Remove(bool keep) {
  {
    std::lock_guard<std::mutex> lock(flush_mutex_);
    if (journal_fd_ >= 0) ::close(journal_fd_);
    journal_fd_ = -1;
  }
  std::error_code error;
  const fs::path dir(dir_);
  const fs::path root = dir.parent_path().parent_path();
  if (keep) {
    fs::create_directories(root / "evicted", error);
    fs::remove_all(root / "evicted" / dir.filename(), error);
    fs::rename(dir, root / "evicted" / dir.filename(), error);
  } else {
    fs::remove_all(dir, error);
  }
  if (error) spdlog::error("state directory: cannot remove {}: {}", dir_, error.message());
  (void)SyncFolder(dir.parent_path().string());
}

}  // namespace vantage::server
