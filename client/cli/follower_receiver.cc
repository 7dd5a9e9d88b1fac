// aquavis-follower-receiver: the reference receiver of `aquavis follow` messages, standing in for
// the vehicle's waypoint follower. It listens on UDP or TCP, checks every message (a JSON object
// whose seq goes up by one, with plan_id, stamp and waypoints that each have x, y, z and roll) and
// prints it to stdout.
// Flags and exit codes: `aquavis-follower-receiver --help` (the table in main()).
#include <arpa/inet.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include "aquavis/program/flag_table.h"

namespace {

int Fail(const std::string& m) {
  std::fprintf(stderr, "aquavis-follower-receiver: %s\n", m.c_str());
  return 1;
}

bool Valid(const std::string& line, long* seq, std::string* why) {
  google::protobuf::Struct s;
  if (!google::protobuf::util::JsonStringToMessage(line, &s).ok()) return *why = "not JSON", false;
  const auto& f = s.fields();
  for (const char* k : {"seq", "plan_id", "stamp", "waypoints"}) {
    if (!f.count(k)) return *why = std::string("missing \"") + k + "\"", false;
  }
  const long got = static_cast<long>(f.at("seq").number_value());
  if (got != *seq + 1)
    return *why = "seq " + std::to_string(got) + " after " + std::to_string(*seq), false;
  *seq = got;
  const auto& wps = f.at("waypoints").list_value().values();
  if (wps.empty()) return *why = "no waypoints", false;
  for (const auto& w : wps) {
    for (const char* k : {"x", "y", "z", "roll"}) {
      if (!w.struct_value().fields().count(k))
        return *why = std::string("waypoint without ") + k, false;
    }
  }
  return true;
}

// "udp:HOST:PORT" or "tcp:HOST:PORT" as an IPv4 address; "" or the reason it is not one.
std::string ParseListen(const std::string& listen, bool* udp, sockaddr_in* addr) {
  *udp = listen.rfind("udp:", 0) == 0;
  if (!*udp && listen.rfind("tcp:", 0) != 0) return "expected udp:HOST:PORT or tcp:HOST:PORT";
  const std::size_t colon = listen.rfind(':');
  *addr = {};
  addr->sin_family = AF_INET;
  char* port_end = nullptr;
  const long port = std::strtol(listen.c_str() + colon + 1, &port_end, 10);
  if (colon == std::string::npos || colon < 4 || *port_end != '\0' ||
      port_end == listen.c_str() + colon + 1 || port < 0 || port > 65535) {
    return "expected a port in [0, 65535] after the last ':', got '" + listen + "'";
  }
  addr->sin_port = htons(static_cast<uint16_t>(port));
  if (::inet_pton(AF_INET, listen.substr(4, colon - 4).c_str(), &addr->sin_addr) != 1) {
    return "an IPv4 address is needed, got '" + listen + "'";
  }
  return "";
}

// Receives until `count` messages (0: until the deadline or the TCP sender closes); each line is
// checked and printed. Returns the messages received, or -1 (printed) on a malformed one.
long Receive(int fd, bool udp, long count, std::chrono::steady_clock::time_point end) {
  int conn = -1;
  long seq = 0, got = 0;
  std::string buffer;
  while (count == 0 || got < count) {
    const int ms = static_cast<int>(
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count() * 1000);
    if (ms <= 0) break;
    pollfd p{conn >= 0 ? conn : fd, POLLIN, 0};
    if (::poll(&p, 1, ms) <= 0) continue;
    if (!udp && conn < 0) {
      conn = ::accept(fd, nullptr, nullptr);
      continue;
    }
    char buf[65536];
    const ssize_t n = ::recv(conn >= 0 ? conn : fd, buf, sizeof buf, 0);
    if (n <= 0) {
      if (!udp) break;  // the sender closed the connection
      continue;
    }
    buffer.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = buffer.find('\n')) != std::string::npos) {
      const std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      std::string why;
      if (!Valid(line, &seq, &why)) {
        Fail(std::string("malformed message: ").append(why).append(": ").append(line));
        return -1;
      }
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
      ++got;
    }
  }
  return got;
}

}  // namespace

int main(int argc, char** argv) {
  std::string listen = "udp:127.0.0.1:0", port_file;
  long count = 0;
  double timeout = 60;
  aquavis::program::FlagTable t(
      "aquavis-follower-receiver",
      "The reference receiver of aquavis follow messages, standing in for the vehicle's waypoint "
      "follower: checks every message (JSON with seq going up by one, plan_id, stamp, waypoints "
      "of x, y, z, roll) and prints it on stdout.");
  t.String("--listen", &listen, "udp:HOST:PORT|tcp:HOST:PORT", "where to listen (port 0: any)");
  t.String("--port-file", &port_file, "FILE", "once listening, write the port number here");
  t.Int("--count", &count, 0, std::numeric_limits<long>::max(), "N",
        "exit 0 once N messages arrived (0: run until the timeout or the TCP sender closes)");
  t.Number("--timeout", &timeout, 0, 86400, true, "SECONDS", "give up after this long");
  t.ExitCode(0, "--count messages arrived (without --count: the timeout, or the sender closed)");
  t.ExitCode(1, "a malformed message, a socket error, or the timeout before --count messages");
  t.ParseOrExit(argc, argv);
  bool udp = false;
  sockaddr_in addr{};
  if (const std::string why = ParseListen(listen, &udp, &addr); !why.empty()) {
    t.Fail("--listen: " + why);
  }
  const int fd = ::socket(AF_INET, udp ? SOCK_DGRAM : SOCK_STREAM, 0);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    return Fail("--listen " + listen + ": cannot bind");
  }
  if (!udp) ::listen(fd, 1);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  if (!port_file.empty()) {
    std::ofstream(port_file + ".tmp") << ntohs(addr.sin_port) << "\n";
    std::rename((port_file + ".tmp").c_str(), port_file.c_str());
  }
  const long got = Receive(fd, udp, count,
                           std::chrono::steady_clock::now() +
                               std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(timeout)));
  if (got < 0) return 1;
  if (count > 0 && got < count) {
    return Fail("timed out after " + std::to_string(got) + " of " + std::to_string(count) +
                " messages");
  }
  return 0;
}
