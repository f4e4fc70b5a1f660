// Typed strategy parameters: declared with defaults, ranges and a description, parsed strictly
// from the string map that arrives from the wire or the command line.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vantage/status.h"

namespace vantage {

using ParamMap = std::map<std::string, std::string>;

enum class ParamType { kInt, kDouble, kBool, kChoice };

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::string default_value;  // as text, parsed like a user's value
  double min = 0;             // inclusive range for kInt and kDouble
  double max = 0;
  std::vector<std::string> choices;  // for kChoice
  std::string description;

  static ParamSpec Int(std::string name, std::int64_t default_value, std::int64_t min,
                       std::int64_t max, std::string description);
  static ParamSpec Double(std::string name, double default_value, double min, double max,
                          std::string description);
  static ParamSpec Bool(std::string name, bool default_value, std::string description);
  static ParamSpec Choice(std::string name, std::string default_value,
                          std::vector<std::string> choices, std::string description);

  // "[0, 1]", "one of: box, shell", "true or false".
  std::string AllowedText() const;
};

// Parsed values for one strategy; every declared parameter has a value.
class ParamValues {
 public:
  std::int64_t Int(const std::string& name) const;
  double Double(const std::string& name) const;
  bool Bool(const std::string& name) const;
  const std::string& Choice(const std::string& name) const;
  // Values as text after parsing (defaults filled in), for reports.
  const ParamMap& AsText() const { return text_; }

 private:
  friend StatusOr<ParamValues> ParseParams(const std::string&, const std::vector<ParamSpec>&,
                                           const ParamMap&);
  std::map<std::string, double> numbers_;
  std::map<std::string, std::string> choices_;
  ParamMap text_;
};

// Parses `given` against `specs`: an unknown key, an unparsable value or an out-of-range value is
// an invalid_argument naming `owner` and the key, with the allowed keys or range.
StatusOr<ParamValues> ParseParams(const std::string& owner, const std::vector<ParamSpec>& specs,
                                  const ParamMap& given);

}  // namespace vantage
