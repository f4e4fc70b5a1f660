#include "vantage/wire/error_details.h"

#include <cctype>
#include <vector>

#include "google/rpc/error_details.pb.h"

namespace vantage::wire {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

constexpr int kMaxDepth = 6;  // a request's fields nest no deeper than this

// Words that begin sentences as well as name fields: a message beginning with one names that
// field only when it is the request's own (a top-level field, or a path from the top).
bool IsAlsoAWord(std::string_view word) {
  for (std::string_view common :
       {"a",     "d",     "unknown", "free", "message", "code", "max", "min",
        "count", "state", "path",    "type", "name",    "no",   "the", "one",
        "it",    "each",  "every",   "this", "data",    "model"}) {
    if (word == common) return true;
  }
  return false;
}

bool IsPathCharacter(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' ||
         c == ']';
}

// "robot_states[2]" -> "robot_states"; a segment that is not a name (with an index) gives "".
std::string NameOf(std::string_view segment) {
  const std::size_t bracket = segment.find('[');
  std::string_view name = segment.substr(0, bracket);
  if (bracket != std::string_view::npos) {
    const std::string_view index = segment.substr(bracket);
    if (index.size() < 3 || index.back() != ']') return "";
    for (char c : index.substr(1, index.size() - 2)) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return "";
    }
  }
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front()))) return "";
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return "";
  }
  return std::string(name);
}

std::vector<std::string_view> Split(std::string_view path) {
  std::vector<std::string_view> segments;
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string_view::npos;
       dot = path.find('.', start)) {
    segments.push_back(path.substr(start, dot - start));
    start = dot + 1;
  }
  segments.push_back(path.substr(start));
  return segments;
}

// The field `segments` name from `type` down, or null when one is not a field there.
const FieldDescriptor* Walk(const Descriptor& type, const std::vector<std::string_view>& segments,
                            std::size_t first) {
  const Descriptor* at = &type;
  const FieldDescriptor* field = nullptr;
  for (std::size_t i = first; i < segments.size(); ++i) {
    if (at == nullptr) return nullptr;
    field = at->FindFieldByName(NameOf(segments[i]));
    if (field == nullptr) return nullptr;
    at = field->message_type();
  }
  return field;
}

// Every path below `type` (of at most kMaxDepth fields) at which `segments` resolve.
void Find(const Descriptor& type, const std::vector<std::string_view>& segments,
          const std::string& prefix, int depth, std::vector<std::string>* found) {
  if (Walk(type, segments, 0) != nullptr) found->push_back(prefix);
  if (depth == kMaxDepth) return;
  for (int i = 0; i < type.field_count(); ++i) {
    const FieldDescriptor* field = type.field(i);
    if (field->message_type() == nullptr || field->message_type() == &type) continue;
    Find(*field->message_type(), segments, prefix + field->name() + ".", depth + 1, found);
  }
}

}  // namespace

std::optional<std::string> FieldPathIn(std::string_view message, const Descriptor& request) {
  std::size_t end = 0;
  while (end < message.size() && IsPathCharacter(message[end])) ++end;
  std::string_view path = message.substr(0, end);
  while (!path.empty() && path.back() == '.') path.remove_suffix(1);  // the end of a sentence
  if (path.empty()) return std::nullopt;
  const std::vector<std::string_view> segments = Split(path);
  for (std::string_view segment : segments) {
    if (NameOf(segment).empty()) return std::nullopt;
  }
  if (Walk(request, segments, 0) != nullptr) return std::string(path);
  if (segments.size() == 1 && IsAlsoAWord(NameOf(segments.front()))) return std::nullopt;
  std::vector<std::string> found;
  Find(request, segments, "", 0, &found);
  if (found.size() != 1) return std::nullopt;  // none, or not one field
  return found.front() + std::string(path);
}

google::rpc::Status DetailsOf(const Status& status, const std::string& message,
                              const Descriptor* request) {
  google::rpc::Status details;
  details.set_message(message);
  if (status.code() == StatusCode::kInvalidArgument && request != nullptr) {
    if (std::optional<std::string> field = FieldPathIn(message, *request)) {
      google::rpc::BadRequest bad_request;
      google::rpc::BadRequest::FieldViolation* violation = bad_request.add_field_violations();
      violation->set_field(*field);
      violation->set_description(message);
      details.add_details()->PackFrom(bad_request);
    }
  } else if (status.code() == StatusCode::kResourceExhausted) {
    google::rpc::QuotaFailure quota;
    google::rpc::QuotaFailure::Violation* violation = quota.add_violations();
    violation->set_subject(status.subject().empty() ? "server" : status.subject());
    violation->set_description(message);
    details.add_details()->PackFrom(quota);
  }
  return details;
}

}  // namespace vantage::wire
