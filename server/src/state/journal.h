// The journal's framing, apart from any file so that its reader can be tested (and fuzzed) on
// bytes alone. A record is: u32 length, u32 crc32 (of the rest), u8 codec, the payload (an
// IntegrateScanRequest as received, zstd-compressed with codec 1); integers little-endian.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vantage::server {

enum class JournalCodec : std::uint8_t { kRaw = 0, kZstd = 1 };

// Each record of `data`, in order, until the end or the first record that is torn or fails its
// checksum. `clean_end` is where the good records end; `torn_tail` says the rest is one bad record
// reaching to the end (dropped), `corrupt` that good data follows a bad record (the journal cannot
// be trusted).
struct JournalContents {
  std::vector<std::string> records;
  std::size_t clean_end = 0;
  bool torn_tail = false;
  bool corrupt = false;
  std::string error;  // what was wrong
};
JournalContents ReadJournal(const std::string& data);
// One record as the journal holds it.
std::string FrameRecord(const std::string& payload, JournalCodec codec);

// The CRC-32 of the records' framing; session.pb keeps the snapshot's too.
std::uint32_t Crc32(const char* data, std::size_t size);

}  // namespace vantage::server
