#include "request_log.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <sstream>

namespace aquavis::service {
namespace {

std::atomic<int> g_level{static_cast<int>(LogLevel::kInfo)};
std::mutex g_mu;

const char* Name(LogLevel l) {
  switch (l) {
    case LogLevel::kError:
      return "error";
    case LogLevel::kWarn:
      return "warn";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kDebug:
      return "debug";
  }
  return "info";
}

void Emit(LogLevel level, const std::string& body) {
  const double ts =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::lock_guard<std::mutex> lock(g_mu);
  std::fprintf(stderr, "{\"ts\":%.3f,\"level\":\"%s\",%s}\n", ts, Name(level), body.c_str());
  std::fflush(stderr);
}

}  // namespace

void SetLogLevel(const std::string& level) {
  LogLevel l = LogLevel::kInfo;
  if (level == "error") l = LogLevel::kError;
  if (level == "warn") l = LogLevel::kWarn;
  if (level == "debug") l = LogLevel::kDebug;
  g_level = static_cast<int>(l);
}

bool LogEnabled(LogLevel level) { return static_cast<int>(level) <= g_level.load(); }

void Log(LogLevel level, const std::string& message) {
  if (LogEnabled(level)) Emit(level, "\"msg\":" + JsonString(message));
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

void LogRequest(const RequestLog& e) {
  if (!LogEnabled(LogLevel::kInfo)) return;
  std::ostringstream os;
  os.precision(6);
  os << "\"msg\":\"request\",\"request_id\":" << e.id << ",\"method\":" << JsonString(e.method)
     << ",\"code\":" << JsonString(e.code) << ",\"outcome\":" << JsonString(e.outcome)
     << ",\"points\":" << e.points << ",\"bytes\":" << e.bytes << ",\"iterations\":" << e.iterations
     << ",\"budget_s\":" << e.budget_s << ",\"queued_s\":" << e.queued_s
     << ",\"worker_s\":" << e.worker_s << ",\"objectives_s\":" << e.objectives_s
     << ",\"warm_start_s\":" << e.warm_start_s << ",\"optimization_s\":" << e.optimization_s
     << ",\"evaluation_s\":" << e.evaluation_s << ",\"total_s\":" << e.total_s;
  if (!e.message.empty()) os << ",\"message\":" << JsonString(e.message);
  if (!e.peer.empty()) os << ",\"peer\":" << JsonString(e.peer);
  if (!e.identity.empty()) os << ",\"identity\":" << JsonString(e.identity);
  Emit(LogLevel::kInfo, os.str());
}

}  // namespace aquavis::service
