#include "vantage/parameters.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vantage {
namespace {

std::string Number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

std::string Join(const std::vector<std::string>& items) {
  std::string joined;
  for (const std::string& item : items) {
    if (!joined.empty()) joined += ", ";
    joined += item;
  }
  return joined;
}

// Parses the whole of `text` as T, or fails.
template <typename T>
bool ParseWhole(const std::string& text, T* value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(first, last, *value);
  return error == std::errc() && end == last;
}

}  // namespace

ParamSpec ParamSpec::Int(std::string name, std::int64_t default_value, std::int64_t min,
                         std::int64_t max, std::string description) {
  return {std::move(name),       ParamType::kInt, std::to_string(default_value),
          double(min),           double(max),     {},
          std::move(description)};
}

ParamSpec ParamSpec::Double(std::string name, double default_value, double min, double max,
                            std::string description) {
  return {std::move(name),       ParamType::kDouble, Number(default_value), min, max, {},
          std::move(description)};
}

ParamSpec ParamSpec::Bool(std::string name, bool default_value, std::string description) {
  return {std::move(name),       ParamType::kBool, default_value ? "true" : "false", 0, 1, {},
          std::move(description)};
}

ParamSpec ParamSpec::Choice(std::string name, std::string default_value,
                            std::vector<std::string> choices, std::string description) {
  return {std::move(name),    ParamType::kChoice,    std::move(default_value), 0, 0,
          std::move(choices), std::move(description)};
}

std::string ParamSpec::AllowedText() const {
  switch (type) {
    case ParamType::kInt:
      return "an integer in [" + Number(min) + ", " + Number(max) + "]";
    case ParamType::kDouble:
      return "a number in [" + Number(min) + ", " + Number(max) + "]";
    case ParamType::kBool:
      return "true or false";
    case ParamType::kChoice:
      return "one of: " + Join(choices);
  }
  return "";
}

const std::string& ParamValues::Choice(const std::string& name) const {
  const auto it = choices_.find(name);
  if (it == choices_.end()) throw std::logic_error("undeclared choice parameter " + name);
  return it->second;
}

double ParamValues::Double(const std::string& name) const {
  const auto it = numbers_.find(name);
  if (it == numbers_.end()) throw std::logic_error("undeclared parameter " + name);
  return it->second;
}

std::int64_t ParamValues::Int(const std::string& name) const {
  return static_cast<std::int64_t>(Double(name));
}

bool ParamValues::Bool(const std::string& name) const { return Double(name) != 0.0; }

StatusOr<ParamValues> ParseParams(const std::string& owner, const std::vector<ParamSpec>& specs,
                                  const ParamMap& given) {
  std::vector<std::string> names;
  for (const ParamSpec& spec : specs) names.push_back(spec.name);
  for (const auto& [key, value] : given) {
    bool known = false;
    for (const ParamSpec& spec : specs) known = known || spec.name == key;
    if (!known) {
      return Status::InvalidArgument(
          owner + ": unknown parameter '" + key + "'; " +
          (names.empty() ? std::string("it takes no parameters") : "available: " + Join(names)));
    }
  }
  ParamValues values;
  for (const ParamSpec& spec : specs) {
    const auto it = given.find(spec.name);
    const std::string& text = it == given.end() ? spec.default_value : it->second;
    const auto invalid = [&] {
      return Status::InvalidArgument(owner + ": parameter '" + spec.name + "' must be " +
                                     spec.AllowedText() + ", got '" + text + "'");
    };
    switch (spec.type) {
      case ParamType::kInt: {
        std::int64_t value = 0;
        if (!ParseWhole(text, &value) || double(value) < spec.min || double(value) > spec.max) {
          return invalid();
        }
        values.numbers_[spec.name] = double(value);
        values.text_[spec.name] = std::to_string(value);
        break;
      }
      case ParamType::kDouble: {
        double value = 0;
        if (!ParseWhole(text, &value) || !std::isfinite(value) || value < spec.min ||
            value > spec.max) {
          return invalid();
        }
        values.numbers_[spec.name] = value;
        values.text_[spec.name] = Number(value);
        break;
      }
      case ParamType::kBool: {
        if (text != "true" && text != "false" && text != "1" && text != "0") return invalid();
        const bool value = text == "true" || text == "1";
        values.numbers_[spec.name] = value ? 1.0 : 0.0;
        values.text_[spec.name] = value ? "true" : "false";
        break;
      }
      case ParamType::kChoice: {
        bool listed = false;
        for (const std::string& choice : spec.choices) listed = listed || choice == text;
        if (!listed) return invalid();
        values.choices_[spec.name] = text;
        values.text_[spec.name] = text;
        break;
      }
    }
  }
  return values;
}

}  // namespace vantage
