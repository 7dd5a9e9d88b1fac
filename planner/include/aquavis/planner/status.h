// Contract errors at the public API: a status code plus a message of the form
// "<field>: <reason>" (for example "robot.cameras[1].hfov: must be in (0, pi), got 4.2").
// Planning outcomes are not errors; they are enums of their own (see the optimizer).
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace aquavis {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     ///< The input breaks the documented contract.
  kFailedPrecondition,  ///< Well-formed input that cannot be planned (e.g. start in collision).
  kResourceExhausted,   ///< Over a documented size limit.
  kInternal,            ///< A bug or a dependency failure; never expected.
  kCancelled,           ///< The stop condition fired before the work finished (not an error).
};

/// Stable lower-case name of the code, e.g. "invalid_argument" (every planner enum's ToString
/// is lower_snake_case; the service edge speaks gRPC's code names).
const char* ToString(StatusCode code);

class Status {
 public:
  Status() = default;  ///< OK.
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }
  /// Message "<field>: <reason>".
  static Status InvalidArgument(const std::string& field, const std::string& reason) {
    return {StatusCode::kInvalidArgument, field + ": " + reason};
  }
  static Status FailedPrecondition(std::string message) {
    return {StatusCode::kFailedPrecondition, std::move(message)};
  }
  static Status ResourceExhausted(std::string message) {
    return {StatusCode::kResourceExhausted, std::move(message)};
  }
  static Status Internal(std::string message) {
    return {StatusCode::kInternal, std::move(message)};
  }
  static Status Cancelled(std::string message) {
    return {StatusCode::kCancelled, std::move(message)};
  }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  /// "OK" or "INVALID_ARGUMENT: <message>".
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

/// A value or the error that prevented it. Accessing value() of an error is a contract violation
/// (checked with an assert-like abort, never undefined behaviour).
template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT(google-explicit-constructor)
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    if (status_.ok()) status_ = Status::Internal("StatusOr constructed from an OK status");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const T& value() const& {
    Check();
    return *value_;
  }
  T& value() & {
    Check();
    return *value_;
  }
  T&& value() && {
    Check();
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  void Check() const;
  Status status_;
  std::optional<T> value_;
};

[[noreturn]] void AbortOnBadStatusOrAccess(const Status& status);

template <typename T>
void StatusOr<T>::Check() const {
  if (!value_.has_value()) AbortOnBadStatusOrAccess(status_);
}

}  // namespace aquavis

/// Returns the Status of `expr` from the enclosing function when it is not OK.
#define AQUAVIS_RETURN_IF_ERROR(expr) \
  do {                                \
    ::aquavis::Status _st = (expr);   \
    if (!_st.ok()) return _st;        \
  } while (0)
