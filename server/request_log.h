// Logging: one JSON object per line on stderr. Requests log at info level, one line each, with
// the request id, method, code, outcome, points and timings; start-up and shutdown at info, worker
// failures at warn or error. Thread-safe.
#pragma once

#include <cstdint>
#include <string>

namespace aquavis::service {

enum class LogLevel { kError = 0, kWarn = 1, kInfo = 2, kDebug = 3 };
void SetLogLevel(const std::string& level);  ///< "error", "warn", "info", "debug"
bool LogEnabled(LogLevel level);
void Log(LogLevel level, const std::string& message);

struct RequestLog {
  std::uint64_t id = 0;
  std::string method;
  std::string peer;      ///< the client's address as gRPC gives it, e.g. "ipv4:127.0.0.1:40412"
  std::string identity;  ///< with mTLS: the client certificate's identity (authz_policy.h)
  std::string code;
  std::string message;  ///< the status message for errors
  std::string outcome;  ///< plan outcome, "EXTRACTED", "EVALUATED" or ""
  std::uint64_t points = 0;
  std::uint64_t bytes = 0;
  int iterations = 0;
  double budget_s = 0, queued_s = 0, worker_s = 0, total_s = 0;
  double objectives_s = 0, warm_start_s = 0, optimization_s = 0, evaluation_s = 0;
};
void LogRequest(const RequestLog& entry);

/// JSON string escaping (quotes included).
std::string JsonString(const std::string& s);

}  // namespace aquavis::service
