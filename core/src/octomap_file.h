// OctoMap's .bt and .ot files, checked before OctoMap reads them. OctoMap's readers trust their
// input: data that ends early makes them read on with stale bytes (a damaged .bt of 657 bytes
// grew a tree without end), and nothing bounds the nesting or the values. Here the header is
// parsed and the node data walked as OctoMap's reader will walk it, so that OctoMap only ever
// reads data that is whole.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "vantage/partial_model.h"
#include "vantage/status.h"

namespace vantage {

struct OctomapFileHeader {
  std::string id;        // the tree type: "OcTree" for an occupancy tree
  std::size_t size = 0;  // its node count
  double resolution = 0;
  std::size_t data_offset = 0;  // where the node data begins
};

// The header of a .bt ("# Octomap OcTree binary file") or .ot ("# Octomap OcTree file") file: its
// first line, comment lines, then `id`, `size`, `res` and `data` lines. invalid_argument saying
// what is wrong otherwise.
StatusOr<OctomapFileHeader> ReadOctomapFileHeader(std::string_view file, ModelFormat format);

// Walks the node data after the header: a .bt's two bytes of child codes per inner node, an .ot's
// float value and child bits per node. The data must hold exactly `header.size` nodes, nest no
// deeper than OctoMap's 16 levels, end where the tree ends and (.ot) hold finite values.
Status CheckOctomapNodes(std::string_view data, ModelFormat format, std::size_t size);

}  // namespace vantage
