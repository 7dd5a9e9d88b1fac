#include "server_process.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "aquavis/convert/convert.h"

extern char** environ;

namespace aquavis::testing {

ServerProcess::ServerProcess(std::vector<std::string> extra, bool wait_serving) {
  char tmpl[] = "/tmp/aquavis-server-test-XXXXXX";
  dir_ = ::mkdtemp(tmpl);
  const std::string port_file = dir_ + "/ports";
  std::vector<std::string> args = {
      AQUAVIS_SERVER_BINARY, "--listen",    "127.0.0.1:0", "--metrics-address",
      "127.0.0.1:0",         "--port-file", port_file};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, (dir_ + "/stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  const int rc = ::posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << argv[0];
    pid_ = -1;
    return;
  }
  // The port file appears once the server listens.
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::ifstream in(port_file);
    std::string k1, k2;
    if (in >> k1 >> port_ >> k2 >> metrics_port_) break;
    int st;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      ADD_FAILURE() << "aquavis-server exited at start-up:\n" << Log();
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (port_ == 0) {
    ADD_FAILURE() << "no port file after 60 s:\n" << Log();
    return;
  }
  if (!wait_serving) return;
  grpc::HealthCheckServiceInterface* unused = nullptr;
  (void)unused;
  auto channel = Channel();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (Log().find("\"serving:") != std::string::npos) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "server not serving after 120 s:\n" << Log();
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) Signal(SIGKILL, std::chrono::seconds(10));
  if (!dir_.empty()) {
    std::system(("rm -rf " + dir_).c_str());
  }
}

std::shared_ptr<grpc::Channel> ServerProcess::Channel() const {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(256 << 20);
  args.SetMaxSendMessageSize(256 << 20);
  return grpc::CreateCustomChannel(address(), grpc::InsecureChannelCredentials(), args);
}

std::unique_ptr<aquavis::v1::PlannerService::Stub> ServerProcess::Stub() const {
  return aquavis::v1::PlannerService::NewStub(Channel());
}

int ServerProcess::Signal(int sig, std::chrono::duration<double> timeout) {
  if (pid_ <= 0) return -1;
  ::kill(pid_, sig);
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < timeout) {
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

std::vector<pid_t> ServerProcess::Workers() const {
  std::vector<pid_t> out;
  DIR* d = ::opendir("/proc");
  if (d == nullptr) return out;
  while (dirent* e = ::readdir(d)) {
    const pid_t p = std::atoi(e->d_name);
    if (p <= 0) continue;
    std::ifstream stat("/proc/" + std::string(e->d_name) + "/stat");
    std::string line;
    std::getline(stat, line);
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid;
    rest >> state >> ppid;
    if (ppid == pid_ && state != 'Z') out.push_back(p);
  }
  ::closedir(d);
  return out;
}

std::string ServerProcess::Log() const {
  std::ifstream in(dir_ + "/stderr");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string HttpGet(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string out;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    const std::string req = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (::write(fd, req.data(), req.size()) == static_cast<ssize_t>(req.size())) {
      char buf[65536];
      ssize_t n;
      while ((n = ::read(fd, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  const std::size_t body = out.find("\r\n\r\n");
  return body == std::string::npos ? "" : out.substr(body + 4);
}

std::map<std::string, double> ParseMetrics(const std::string& text) {
  std::map<std::string, double> m;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t sp = line.rfind(' ');
    if (sp == std::string::npos) continue;
    m[line.substr(0, sp)] = std::strtod(line.c_str() + sp + 1, nullptr);
  }
  return m;
}

double Metric(const std::map<std::string, double>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? 0.0 : it->second;
}

double MetricNow(const ServerProcess& server, const std::string& key) {
  return Metric(ParseMetrics(HttpGet(server.metrics_port(), "/metrics")), key);
}

bool WaitFor(const std::function<bool()>& pred, double seconds) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(seconds * 1000));
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

aquavis::v1::PlanRequest PlanRequestFor(const BuiltinScene& s, bool aquanav) {
  aquavis::v1::PlanRequest r = convert::ToPlanRequest(s);
  r.mutable_options()->set_aquanav_mode(aquanav);
  r.mutable_options()->set_time_budget(60);  // sanitizers are slow; outcomes must not depend on it
  return r;
}

aquavis::v1::PlanRequest SlowPlanRequest() {
  // Pillars with the goal shut inside a closed hollow box (walls 0.2 m, 3 m inside, the body at
  // the goal 1.2 m clear of them): no trajectory exists, and with the warm starts off and no
  // iteration limit to speak of the one solve iterates (about 10 ms an iteration in a release
  // build) until the budget or a stop. At 200 states the infeasibility stall rule does not end
  // it (measured: 60 s, 6,170 iterations; at 30 or 100 states, since the distances are
  // certified, the solve is declared infeasible after ~700 iterations, 3-4 s). The preparation
  // (collision index, DBSCAN) stays short, so stops land in Ipopt iterations.
  BuiltinScene s = PillarsScene();
  constexpr double kHalf = 1.6, kWall = 0.2;
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = s.goal;
      pose.translation()[axis] += side * kHalf;
      Eigen::Vector3d size = Eigen::Vector3d::Constant(2 * kHalf + kWall);
      size[axis] = kWall;
      s.scene.obstacles.push_back(aquavis::Obstacle::Box(pose, size));
    }
  }
  aquavis::v1::PlanRequest r = PlanRequestFor(s, false);
  r.mutable_options()->set_states(200);  // a stop lands within one ~10 ms iteration
  r.mutable_options()->set_time_budget(60);
  r.mutable_options()->set_max_iterations(100000);
  r.mutable_options()->set_sampling_warm_start(false);
  r.mutable_options()->set_detours(false);
  return r;
}

}  // namespace aquavis::testing
