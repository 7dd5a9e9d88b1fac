// Contract errors at every public API of AquaVis: a status code plus a message of the form
// "<field>: <reason>" (for example "robot.cameras[1].hfov: must be in (0, pi), got 4.2").
// Planning outcomes are not errors; they are enums of their own (see the optimizer).
// Part of the support floor (support/, aquavis::status): header-only and dependency-free, so the
// planner, the server's flag parsing and the tools report errors the same way without including
// one another.
#pragma once

#include <cstdio>
#include <cstdlib>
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
inline const char* ToString(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kFailedPrecondition:
      return "failed_precondition";
    case StatusCode::kResourceExhausted:
      return "resource_exhausted";
    case StatusCode::kInternal:
      return "internal";
    case StatusCode::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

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

inline std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(aquavis::ToString(code_)) + ": " + message_;
}

/// Reading the value of an error is a programming error in the caller; fail loudly.
[[noreturn]] inline void AbortOnBadStatusOrAccess(const Status& status) {
  std::fprintf(stderr, "aquavis: value() of a StatusOr holding %s\n", status.ToString().c_str());
  std::abort();
}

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
