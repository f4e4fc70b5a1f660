// Status values for errors a caller can cause; exceptions are kept for broken invariants.
#pragma once

#include <cassert>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace vantage {

enum class StatusCode {
  kOk,
  kInvalidArgument,
  kNotFound,
  kFailedPrecondition,
  kAlreadyExists,
  kResourceExhausted,
  kCancelled,
  kDeadlineExceeded,
  kInternal,
  kUnauthenticated,  // no valid credentials (the service's; core never returns it)
};

// Stable lower-case name of a code ("invalid_argument"), for logs and messages.
const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }
  static Status InvalidArgument(std::string message) {
    return {StatusCode::kInvalidArgument, std::move(message)};
  }
  static Status NotFound(std::string message) {
    return {StatusCode::kNotFound, std::move(message)};
  }
  static Status FailedPrecondition(std::string message) {
    return {StatusCode::kFailedPrecondition, std::move(message)};
  }
  static Status AlreadyExists(std::string message) {
    return {StatusCode::kAlreadyExists, std::move(message)};
  }
  static Status ResourceExhausted(std::string message) {
    return {StatusCode::kResourceExhausted, std::move(message)};
  }
  static Status Cancelled(std::string message) {
    return {StatusCode::kCancelled, std::move(message)};
  }
  static Status DeadlineExceeded(std::string message) {
    return {StatusCode::kDeadlineExceeded, std::move(message)};
  }
  static Status Internal(std::string message) {
    return {StatusCode::kInternal, std::move(message)};
  }
  static Status Unauthenticated(std::string message) {
    return {StatusCode::kUnauthenticated, std::move(message)};
  }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "invalid_argument: resolution must be > 0".
  std::string ToString() const;

  // What a resource_exhausted status ran out of, as a program may tell one limit from another
  // ("tenant:alice/sessions", "request/points"): the subject of the service's QuotaFailure.
  const std::string& subject() const { return subject_; }
  Status WithSubject(std::string subject) && {
    subject_ = std::move(subject);
    return std::move(*this);
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::string subject_;
};

// Either a value or a non-OK status.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  StatusOr(Status status) : value_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    if (std::get<Status>(value_).ok()) {
      throw std::logic_error("StatusOr constructed from an OK status without a value");
    }
  }

  bool ok() const { return std::holds_alternative<T>(value_); }
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(value_); }

  const T& value() const& { return checked(); }
  T& value() & { return checked(); }
  T&& value() && { return std::move(checked()); }
  const T& operator*() const& { return checked(); }
  T& operator*() & { return checked(); }
  const T* operator->() const { return &checked(); }
  T* operator->() { return &checked(); }

 private:
  T& checked() {
    if (!ok()) throw std::logic_error("StatusOr has no value: " + status().ToString());
    return std::get<T>(value_);
  }
  const T& checked() const {
    if (!ok()) throw std::logic_error("StatusOr has no value: " + status().ToString());
    return std::get<T>(value_);
  }

  std::variant<Status, T> value_;
};

// Polled by long computations; returns OK to go on, or the reason to stop
// (kCancelled, kDeadlineExceeded). An empty function never stops.
using StopCheck = std::function<Status()>;

inline Status PollStop(const StopCheck& stop) { return stop ? stop() : Status::Ok(); }

}  // namespace vantage

#define VANTAGE_RETURN_IF_ERROR(expr)              \
  do {                                             \
    ::vantage::Status status_macro_ = (expr);      \
    if (!status_macro_.ok()) return status_macro_; \
  } while (0)
