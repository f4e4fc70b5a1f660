#include "octomap_file.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace vantage {
namespace {

constexpr int kTreeDepth = 16;  // OctoMap's keys: a leaf is 16 levels below the root

// Reads one whitespace-separated token of `text` from `*at`.
std::string_view NextToken(std::string_view text, std::size_t* at) {
  while (*at < text.size() && std::isspace(static_cast<unsigned char>(text[*at]))) ++*at;
  const std::size_t start = *at;
  while (*at < text.size() && !std::isspace(static_cast<unsigned char>(text[*at]))) ++*at;
  return text.substr(start, *at - start);
}

void SkipLine(std::string_view text, std::size_t* at) {
  while (*at < text.size() && text[*at] != '\n') ++*at;
  if (*at < text.size()) ++*at;
}

// The walk over the node data, counting nodes; false when the data is not a whole tree.
class NodeWalk {
 public:
  NodeWalk(std::string_view data, ModelFormat format) : data_(data), format_(format) {}

  Status Run(std::size_t expected) {
    const bool whole = format_ == ModelFormat::kBinary ? BinaryNode(0) : FullNode(0);
    if (!whole) return Status::InvalidArgument("model data is damaged: " + error_);
    if (at_ != data_.size()) {
      return Status::InvalidArgument(
          "model data is damaged: " + std::to_string(data_.size() - at_) +
          " bytes follow the end of the tree");
    }
    if (nodes_ != expected) {
      return Status::InvalidArgument("model data is damaged: the header says " +
                                     std::to_string(expected) + " nodes, the data holds " +
                                     std::to_string(nodes_));
    }
    return Status::Ok();
  }

 private:
  bool Fail(const std::string& why) {
    error_ = why;
    return false;
  }
  bool Take(std::size_t bytes, const char** out) {
    if (data_.size() - at_ < bytes) return Fail("it ends inside the tree");
    *out = data_.data() + at_;
    at_ += bytes;
    return true;
  }
  // A .bt node: two bytes, two bits a child (01 occupied leaf, 10 free leaf, 11 inner, 00 none);
  // the inner children follow, in order, once both bytes are read.
  bool BinaryNode(int depth) {
    const char* bytes = nullptr;
    if (!Take(2, &bytes)) return false;
    ++nodes_;
    const std::uint16_t codes =
        std::uint16_t(std::uint8_t(bytes[0]) | std::uint16_t(std::uint8_t(bytes[1])) << 8);
    for (int child = 0; child < 8; ++child) {
      const int code = codes >> (2 * child) & 3;
      if (code == 0) continue;
      if (code != 3) {
        ++nodes_;
        continue;
      }
      if (depth + 1 >= kTreeDepth) return Fail("it nests deeper than 16 levels");
      if (!BinaryNode(depth + 1)) return false;
    }
    return true;
  }
  // An .ot node: its value (a float log-odds), a byte of child bits, then each child in order.
  bool FullNode(int depth) {
    const char* bytes = nullptr;
    if (!Take(sizeof(float) + 1, &bytes)) return false;
    ++nodes_;
    float value = 0;
    std::memcpy(&value, bytes, sizeof(float));
    if (!std::isfinite(value)) return Fail("a node's value is not a finite number");
    const auto children = std::uint8_t(bytes[sizeof(float)]);
    if (children != 0 && depth >= kTreeDepth) return Fail("it nests deeper than 16 levels");
    for (int child = 0; child < 8; ++child) {
      if ((children >> child & 1) != 0 && !FullNode(depth + 1)) return false;
    }
    return true;
  }

  std::string_view data_;
  ModelFormat format_;
  std::size_t at_ = 0;
  std::size_t nodes_ = 0;
  std::string error_;
};

}  // namespace

StatusOr<OctomapFileHeader> ReadOctomapFileHeader(std::string_view file, ModelFormat format) {
  const std::string_view first_line =
      format == ModelFormat::kBinary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  const char* kind = format == ModelFormat::kBinary ? ".bt" : ".ot";
  if (file.substr(0, first_line.size()) != first_line) {
    return Status::InvalidArgument(std::string("model data is not an OctoMap ") + kind +
                                   " file: it does not begin with \"" + std::string(first_line) +
                                   "\"");
  }
  OctomapFileHeader header;
  bool has_id = false, has_size = false, has_res = false;
  std::size_t at = 0;
  SkipLine(file, &at);
  while (true) {
    const std::size_t token_start = at;
    const std::string_view token = NextToken(file, &at);
    if (token.empty()) {
      return Status::InvalidArgument(std::string("model data is not an OctoMap ") + kind +
                                     " file: its header has no `data` line");
    }
    if (token[0] == '#') {
      at = token_start;
      SkipLine(file, &at);
      continue;
    }
    if (token == "data") {
      SkipLine(file, &at);
      break;
    }
    const std::string_view value = NextToken(file, &at);
    bool parsed = !value.empty();
    if (token == "id") {
      header.id = std::string(value);
      has_id = true;
    } else if (token == "size") {
      parsed =
          parsed && std::from_chars(value.data(), value.data() + value.size(), header.size).ptr ==
                        value.data() + value.size();
      has_size = true;
    } else if (token == "res") {
      const std::string text(value);
      char* end = nullptr;
      header.resolution = std::strtod(text.c_str(), &end);
      parsed = parsed && end == text.c_str() + text.size();
      has_res = true;
    } else {
      return Status::InvalidArgument(std::string("model data is not an OctoMap ") + kind +
                                     " file: an unknown header line '" +
                                     std::string(token.substr(0, 24)) + "'");
    }
    if (!parsed) {
      return Status::InvalidArgument(std::string("model data's header has a bad `") +
                                     std::string(token) + "` value");
    }
  }
  if (!has_id || !has_size || !has_res) {
    return Status::InvalidArgument("model data's header lacks its `id`, `size` or `res` line");
  }
  if (header.id != "OcTree") {
    return Status::InvalidArgument("model data holds an OctoMap tree of type '" +
                                   header.id.substr(0, 24) + "', not an OcTree");
  }
  if (!std::isfinite(header.resolution) || header.resolution <= 0) {
    return Status::InvalidArgument("model data's resolution must be a positive number");
  }
  header.data_offset = at;
  return header;
}

Status CheckOctomapNodes(std::string_view data, ModelFormat format, std::size_t size) {
  if (size == 0) {
    if (!data.empty()) {
      return Status::InvalidArgument("model data is damaged: an empty tree followed by data");
    }
    return Status::Ok();
  }
  return NodeWalk(data, format).Run(size);
}

}  // namespace vantage
