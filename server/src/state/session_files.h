// A session folder's layout, shared by the SessionFiles methods and by the store that creates and
// recovers the folders (SessionFiles itself is declared in state_store.h, with its options).
#pragma once

#include <cstdint>
#include <string>

#include "state/state_store.h"
#include "vantage/status.h"

namespace vantage::server {

inline constexpr const char* kRecordFile = "session.pb";

std::string JournalName(std::uint64_t generation);
std::string SnapshotName(std::uint64_t generation);
std::string NavigationSnapshotName(std::uint64_t generation);

// Opens a journal for appending at its end (creating it empty).
StatusOr<int> OpenJournal(const std::string& path);
// Writes dir/session.pb atomically: the one writer of the record, at creation, compaction and
// every change, so that a crash leaves the old record or the new one.
Status WriteSessionRecord(const std::string& dir, const state::SessionRecord& record);

}  // namespace vantage::server
