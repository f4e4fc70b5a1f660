#include "state/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vantage::server {

Status IoError(const std::string& what, int error) {
  const std::string message = "state directory: " + what + ": " + std::strerror(error);
  if (error == ENOSPC || error == EDQUOT || error == EFBIG)
    return Status::ResourceExhausted(message).WithSubject("server:disk");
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

}  // namespace vantage::server
