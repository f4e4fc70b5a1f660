// A baseline of vantage-bench's figures kept in the repository (bench/baseline.json): a run is
// compared with it and every figure more than 25 % worse is named. A report, never a failure:
// speed depends on the machine, and the baseline says which one it was measured on.
#pragma once

#include <map>
#include <string>

namespace vantage::bench {

// Milliseconds by name; lower is better for every figure.
using Figures = std::map<std::string, double>;

// Writes `figures` with a note of where they were measured; false (and a message on stderr) when
// the file cannot be written.
bool WriteBaseline(const std::string& path, const Figures& figures, const std::string& machine);

// Prints how `figures` compare with the baseline at `path`: the figures more than `worse_by`
// (0.25: 25 %) slower by name, then a count. A missing or unreadable baseline is said so.
void CompareWithBaseline(const std::string& path, const Figures& figures, double worse_by = 0.25);

}  // namespace vantage::bench
