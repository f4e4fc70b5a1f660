// A journal file as recovery reads it: the framing (length, checksum, codec; zstd records
// decompressed) and then each record as the IntegrateScanRequest recovery replays, converted as
// the server converts it. Whatever the bytes, the reader's account must hold together: the good
// records end at clean_end, and a journal it calls whole has nothing after them.
#include <cstdint>
#include <limits>
#include <string>

#include "state/journal.h"
#include "vantage/v1/planner.pb.h"
#include "vantage/wire/conversions.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string journal(reinterpret_cast<const char*>(data), size);
  const vantage::server::JournalContents contents = vantage::server::ReadJournal(journal);
  if (contents.clean_end > size) __builtin_trap();
  if (!contents.torn_tail && !contents.corrupt && contents.clean_end != size) __builtin_trap();
  if ((contents.torn_tail || contents.corrupt) == contents.error.empty()) __builtin_trap();
  for (const std::string& record : contents.records) {
    vantage::v1::IntegrateScanRequest request;
    if (!request.ParseFromString(record)) continue;
    vantage::Scan scan;
    (void)vantage::wire::FromProto(request, vantage::Pose::Identity(),
                                   std::numeric_limits<std::size_t>::max(), &scan);
  }
  return 0;
}
