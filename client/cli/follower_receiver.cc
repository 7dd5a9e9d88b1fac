// aquavis-follower-receiver: the reference receiver of `aquavis follow` messages, standing in for
// the vehicle's waypoint follower. It listens on UDP or TCP, checks every message (a JSON object
// whose seq goes up by one, with plan_id, stamp and waypoints that each have x, y, z and roll) and
// prints it to stdout.
//   aquavis-follower-receiver --listen udp:127.0.0.1:0|tcp:127.0.0.1:0 [--port-file F]
//                             [--count N] [--timeout S (default 60)]
// Exit: 0 once --count messages arrived (without --count: at the timeout or when the TCP sender
// closes); 1 on a malformed message, or a timeout before --count messages.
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
#include <string>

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

}  // namespace

int main(int argc, char** argv) {
  std::string listen = "udp:127.0.0.1:0", port_file;
  long count = 0;
  double timeout = 60;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--listen")
      listen = v;
    else if (k == "--port-file")
      port_file = v;
    else if (k == "--count")
      count = std::atol(v.c_str());
    else if (k == "--timeout")
      timeout = std::atof(v.c_str());
    else
      return Fail(k + ": unknown flag");
  }
  const bool udp = listen.rfind("udp:", 0) == 0;
  if (!udp && listen.rfind("tcp:", 0) != 0) return Fail("--listen: udp:HOST:PORT or tcp:HOST:PORT");
  const std::size_t colon = listen.rfind(':');
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(std::atoi(listen.c_str() + colon + 1)));
  if (::inet_pton(AF_INET, listen.substr(4, colon - 4).c_str(), &addr.sin_addr) != 1) {
    return Fail("--listen: an IPv4 address is needed");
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
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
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
        std::string m = "malformed message: ";
        m += why;
        m += ": ";
        m += line;
        return Fail(m);
      }
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
      ++got;
    }
  }
  if (count > 0 && got < count) {
    return Fail("timed out after " + std::to_string(got) + " of " + std::to_string(count) +
                " messages");
  }
  return 0;
}
