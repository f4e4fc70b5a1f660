#include "state/state_store.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vantage::server {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "vantage-state 1\n";
constexpr int kFormatVersion = 1;

// A failed write as a status a caller can act on: a full disk is RESOURCE_EXHAUSTED, a folder
// that may not be written FAILED_PRECONDITION, anything else INTERNAL.
Status IoError(const std::string& what, int error) {
  const std::string message = "state directory: " + what + ": " + std::strerror(error);
  if (error == ENOSPC || error == EDQUOT || error == EFBIG)
    return Status::ResourceExhausted(message);
  if (error == EROFS || error == EACCES || error == EPERM) {
    return Status::FailedPrecondition(message);
  }
  return Status::Internal(message);
}

Status WriteAll(int fd, const std::string& data, const std::string& what) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t written = ::write(fd, data.data() + done, data.size() - done);
    if (written < 0) {
      if (errno == EINTR) continue;
      return IoError(what, errno);
    }
    done += std::size_t(written);
  }
  return Status::Ok();
}

Status SyncFolder(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return IoError("open " + dir, errno);
  const int synced = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  return synced == 0 ? Status::Ok() : IoError("fsync " + dir, error);
}

// Writes dir/name atomically: a temp file, fsync, rename over the name, fsync of the folder.
Status WriteAtomically(const std::string& dir, const std::string& name, const std::string& data) {
  const std::string path = dir + "/" + name, temp = path + ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return IoError("create " + temp, errno);
  Status status = WriteAll(fd, data, "write " + temp);
  if (status.ok() && ::fdatasync(fd) != 0) status = IoError("fsync " + temp, errno);
  ::close(fd);
  if (status.ok() && ::rename(temp.c_str(), path.c_str()) != 0) {
    status = IoError("rename " + temp, errno);
  }
  if (!status.ok()) {
    ::unlink(temp.c_str());
    return status;
  }
  return SyncFolder(dir);
}

StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::NotFound(path + " is missing");
  std::ostringstream data;
  data << file.rdbuf();
  if (file.bad()) return Status::Internal("cannot read " + path);
  return data.str();
}

std::string JournalName(std::uint64_t generation) {
  return "journal-" + std::to_string(generation);
}
std::string SnapshotName(std::uint64_t generation) {
  return "snapshot-" + std::to_string(generation) + ".ot";
}

void PutU32(std::string* out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out->push_back(char((value >> (8 * i)) & 0xFF));
}
std::uint32_t GetU32(const char* data) {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= std::uint32_t(std::uint8_t(data[i])) << (8 * i);
  return value;
}
std::uint32_t Crc(const char* data, std::size_t size) {
  return std::uint32_t(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(data), uInt(size)));
}

// Opens a journal for appending at its end.
StatusOr<int> OpenJournal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return IoError("open " + path, errno);
  return fd;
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

std::string FrameRecord(const std::string& payload, JournalCodec codec) {
  std::string body(1, char(codec));
  if (codec == JournalCodec::kZstd) {
    std::string packed(ZSTD_compressBound(payload.size()), '\0');
    const std::size_t size =
        ZSTD_compress(packed.data(), packed.size(), payload.data(), payload.size(), 1);
    if (ZSTD_isError(size)) throw std::runtime_error("zstd compression failed");
    packed.resize(size);
    body += packed;
  } else {
    body += payload;
  }
  std::string record;
  record.reserve(8 + body.size());
  PutU32(&record, std::uint32_t(body.size()));
  PutU32(&record, Crc(body.data(), body.size()));
  record += body;
  return record;
}

JournalContents ReadJournal(const std::string& data) {
  JournalContents contents;
  std::size_t at = 0;
  while (at < data.size()) {
    const std::size_t left = data.size() - at;
    if (left < 8) {
      contents.torn_tail = true;
      contents.error = "a record's header is cut short";
      break;
    }
    const std::uint32_t length = GetU32(data.data() + at);
    const std::uint32_t crc = GetU32(data.data() + at + 4);
    if (length < 1 || length > left - 8) {
      contents.torn_tail = true;
      contents.error = "a record's length reaches past the end";
      break;
    }
    const char* body = data.data() + at + 8;
    if (Crc(body, length) != crc) {
      // A bad record at the very end was being written; one with records after it is damage.
      if (at + 8 + length == data.size()) {
        contents.torn_tail = true;
      } else {
        contents.corrupt = true;
      }
      contents.error = "a record fails its checksum";
      break;
    }
    const auto codec = JournalCodec(std::uint8_t(body[0]));
    if (codec == JournalCodec::kRaw) {
      contents.records.emplace_back(body + 1, length - 1);
    } else if (codec == JournalCodec::kZstd) {
      const unsigned long long size = ZSTD_getFrameContentSize(body + 1, length - 1);
      if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN ||
          size > (1ull << 31)) {
        contents.corrupt = true;
        contents.error = "a compressed record is not a zstd frame";
        break;
      }
      std::string payload(size, '\0');
      const std::size_t got = ZSTD_decompress(payload.data(), payload.size(), body + 1, length - 1);
      if (ZSTD_isError(got) || got != size) {
        contents.corrupt = true;
        contents.error = "a compressed record does not decompress";
        break;
      }
      contents.records.push_back(std::move(payload));
    } else {
      contents.corrupt = true;
      contents.error = "a record has an unknown codec " + std::to_string(int(codec));
      break;
    }
    at += 8 + length;
    contents.clean_end = at;
  }
  return contents;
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
  if (options_.fsync == FsyncPolicy::kAlways && ::fdatasync(journal_fd_) != 0) {
    const int error = errno;
    (void)::ftruncate(journal_fd_, off_t(journal_bytes_));
    return IoError("fsync " + dir_ + "/journal", error);
  }
  dirty_ = options_.fsync == FsyncPolicy::kInterval;
  journal_bytes_ += record.size();
  ++journal_records_;
  return Status::Ok();
}

bool SessionFiles::NeedsCompaction() const {
  return journal_records_ >= options_.compact_records || journal_bytes_ >= options_.compact_bytes;
}

Status SessionFiles::Compact(const PartialModel& model, std::uint64_t scans,
                             std::uint64_t sequence) {
  std::lock_guard<std::mutex> record_lock(record_mutex_);
  const std::uint64_t generation = record_.generation() + 1;
  std::ostringstream snapshot;
  VANTAGE_RETURN_IF_ERROR(model.Save(snapshot, ModelFormat::kFull));
  const std::string bytes = std::move(snapshot).str();
  VANTAGE_RETURN_IF_ERROR(WriteAtomically(dir_, SnapshotName(generation), bytes));
  // The new journal exists (empty) before the record names it.
  StatusOr<int> fd = OpenJournal(dir_ + "/" + JournalName(generation));
  if (!fd.ok()) return fd.status();
  state::SessionRecord record = record_;
  record.set_generation(generation);
  record.set_snapshot_scans(scans);
  record.set_snapshot_sequence(sequence);
  record.set_snapshot_bytes(bytes.size());
  record.set_snapshot_crc32(Crc(bytes.data(), bytes.size()));
  const Status updated = WriteAtomically(dir_, "session.pb", record.SerializeAsString());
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
  if (record_.generation() > 0) ::unlink((dir_ + "/" + SnapshotName(record_.generation())).c_str());
  record_ = std::move(record);
  return Status::Ok();
}

Status SessionFiles::Update(const std::function<void(state::SessionRecord*)>& change) {
  std::lock_guard<std::mutex> lock(record_mutex_);
  state::SessionRecord record = record_;
  change(&record);
  if (record.SerializeAsString() == record_.SerializeAsString()) return Status::Ok();
  VANTAGE_RETURN_IF_ERROR(WriteAtomically(dir_, "session.pb", record.SerializeAsString()));
  record_ = std::move(record);
  return Status::Ok();
}

void SessionFiles::Flush() {
  std::lock_guard<std::mutex> lock(flush_mutex_);
  if (!dirty_ || journal_fd_ < 0) return;
  if (::fdatasync(journal_fd_) != 0) {
    spdlog::error("state directory: fsync of {}/journal failed: {}", dir_, std::strerror(errno));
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
  Status status = WriteAtomically(dir, "session.pb", record.SerializeAsString());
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
    const std::string path = dir.string();
    StatusOr<std::string> bytes = ReadFile(path + "/session.pb");
    state::SessionRecord record;
    if (!bytes.ok() || !record.ParseFromString(*bytes) ||
        record.session_id() != dir.filename().string()) {
      Quarantine(path, bytes.ok() ? "session.pb does not parse" : bytes.status().message());
      continue;
    }
    FoundSession session;
    if (record.generation() > 0) {
      StatusOr<std::string> snapshot = ReadFile(path + "/" + SnapshotName(record.generation()));
      if (!snapshot.ok()) {
        Quarantine(path, snapshot.status().message());
        continue;
      }
      if (snapshot->size() != record.snapshot_bytes() ||
          Crc(snapshot->data(), snapshot->size()) != record.snapshot_crc32()) {
        Quarantine(path, "the snapshot " + SnapshotName(record.generation()) +
                             " is damaged (its size or checksum differs from session.pb's)");
        continue;
      }
      session.snapshot = std::move(*snapshot);
    }
    const std::string journal_path = path + "/" + JournalName(record.generation());
    StatusOr<std::string> journal = ReadFile(journal_path);
    if (!journal.ok()) {
      Quarantine(path, journal.status().message());
      continue;
    }
    JournalContents contents = ReadJournal(*journal);
    if (contents.corrupt) {
      Quarantine(path, "the journal is damaged: " + contents.error);
      continue;
    }
    if (contents.torn_tail) {
      spdlog::warn(
          "state directory: session {}: dropped the journal's last record ({}); it was "
          "never acknowledged",
          record.session_id(), contents.error);
      if (::truncate(journal_path.c_str(), off_t(contents.clean_end)) != 0) {
        Quarantine(path, std::string("cannot cut back the journal: ") + std::strerror(errno));
        continue;
      }
    }
    // Leftovers of an interrupted compaction: files of other generations.
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
      const std::string name = entry.path().filename().string();
      if (name != "session.pb" && name != JournalName(record.generation()) &&
          name != SnapshotName(record.generation())) {
        fs::remove(entry.path(), error);
      }
    }
    StatusOr<int> fd = OpenJournal(journal_path);
    if (!fd.ok()) {
      Quarantine(path, fd.status().message());
      continue;
    }
    session.files = std::make_shared<SessionFiles>(path, record, *fd, contents.clean_end,
                                                   contents.records.size(), options_);
    session.records = std::move(contents.records);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      live_.push_back(session.files);
    }
    found.push_back(std::move(session));
  }
  return found;
}

}  // namespace vantage::server
