// The state directory's file primitives: every write the store makes goes through these, so that a
// failure is a status a caller can act on and a replaced file is never seen half-written.
#pragma once

#include <string>

#include "vantage/status.h"

namespace vantage::server {

// A failed write as a status a caller can act on: a full disk is RESOURCE_EXHAUSTED, a folder
// that may not be written FAILED_PRECONDITION, anything else INTERNAL.
Status IoError(const std::string& what, int error);
// Writes all of `data` to `fd` (retrying short and interrupted writes); `what` names it in errors.
Status WriteAll(int fd, const std::string& data, const std::string& what);
// Makes the folder's entries (created, renamed, removed files) durable.
Status SyncFolder(const std::string& dir);
// Writes dir/name atomically: a temp file, fsync, rename over the name, fsync of the folder.
Status WriteAtomically(const std::string& dir, const std::string& name, const std::string& data);
// The whole file; NOT_FOUND ("<path> is missing") when it cannot be opened.
StatusOr<std::string> ReadFile(const std::string& path);

}  // namespace vantage::server
