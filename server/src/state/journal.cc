#include "state/journal.h"

#include <zlib.h>
#include <zstd.h>

#include <stdexcept>
#include <utility>

namespace vantage::server {
namespace {

void PutU32(std::string* out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out->push_back(char((value >> (8 * i)) & 0xFF));
}
std::uint32_t GetU32(const char* data) {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= std::uint32_t(std::uint8_t(data[i])) << (8 * i);
  return value;
}

}  // namespace

std::uint32_t Crc32(const char* data, std::size_t size) {
  return std::uint32_t(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(data), uInt(size)));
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
  PutU32(&record, Crc32(body.data(), body.size()));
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
    if (Crc32(body, length) != crc) {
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

}  // namespace vantage::server
