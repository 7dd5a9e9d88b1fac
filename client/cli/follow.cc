#include "follow.h"

#include <arpa/inet.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "aquavis/client/replanning_session.h"

namespace aquavis::cli {
namespace {

// Where messages go: a connected UDP or TCP socket, or stdout (fd 1).
class Sink {
 public:
  bool Open(const std::string& spec, std::string* error) {
    if (spec == "stdout") {
      fd_ = 1;
      return true;
    }
    const bool udp = spec.rfind("udp:", 0) == 0, tcp = spec.rfind("tcp:", 0) == 0;
    const std::size_t colon = spec.rfind(':');
    if ((!udp && !tcp) || colon <= 4) {
      *error = "--sink " + spec + ": expected udp:HOST:PORT, tcp:HOST:PORT or stdout";
      return false;
    }
    const std::string host = spec.substr(4, colon - 4), port = spec.substr(colon + 1);
    addrinfo hints{}, *res = nullptr;
    hints.ai_family = AF_INET;
    hints.ai_socktype = udp ? SOCK_DGRAM : SOCK_STREAM;
    if (::getaddrinfo(host.c_str(), port.c_str(), &hints, &res) != 0 || res == nullptr) {
      *error = "--sink " + spec + ": cannot resolve";
      return false;
    }
    fd_ = ::socket(res->ai_family, res->ai_socktype, 0);
    const bool ok = fd_ >= 0 && ::connect(fd_, res->ai_addr, res->ai_addrlen) == 0;
    ::freeaddrinfo(res);
    if (!ok) {
      *error = "--sink " + spec + ": cannot connect";
      return false;
    }
    udp_ = udp;
    return true;
  }
  bool Send(const std::string& line) {
    const std::string msg = line + "\n";
    if (udp_) return ::send(fd_, msg.data(), msg.size(), 0) == static_cast<ssize_t>(msg.size());
    std::size_t done = 0;
    while (done < msg.size()) {
      const ssize_t w = ::write(fd_, msg.data() + done, msg.size() - done);
      if (w <= 0) return false;
      done += static_cast<std::size_t>(w);
    }
    return true;
  }
  ~Sink() {
    if (fd_ > 2) ::close(fd_);
  }

 private:
  int fd_ = -1;
  bool udp_ = false;
};

struct Record {
  double t = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::vector<Eigen::Vector3f> points;
};

bool ParseRecord(const std::string& line, Record* r, std::string* why) {
  google::protobuf::Struct s;
  if (!google::protobuf::util::JsonStringToMessage(line, &s).ok()) {
    *why = "not a JSON object";
    return false;
  }
  const auto& f = s.fields();
  auto numbers = [&](const google::protobuf::Value& v, std::vector<double>* out) {
    out->clear();
    for (const auto& x : v.list_value().values()) out->push_back(x.number_value());
  };
  if (!f.count("t") || !f.count("position")) {
    *why = "needs \"t\" and \"position\"";
    return false;
  }
  r->t = f.at("t").number_value();
  std::vector<double> v;
  numbers(f.at("position"), &v);
  if (v.size() != 3) {
    *why = "\"position\" needs 3 numbers";
    return false;
  }
  r->position = {v[0], v[1], v[2]};
  if (f.count("orientation")) {
    numbers(f.at("orientation"), &v);
    if (v.size() != 4) {
      *why = "\"orientation\" needs 4 numbers (w, x, y, z)";
      return false;
    }
    r->orientation = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
  }
  if (f.count("points")) {
    for (const auto& p : f.at("points").list_value().values()) {
      numbers(p, &v);
      if (v.size() != 3) {
        *why = "each of \"points\" needs 3 numbers";
        return false;
      }
      r->points.emplace_back(float(v[0]), float(v[1]), float(v[2]));
    }
  }
  if (!std::isfinite(r->t) || !r->position.allFinite()) {
    *why = "non-finite numbers";
    return false;
  }
  return true;
}

std::string Message(int seq, int plan_id, double stamp, const v1::PlanResponse& plan) {
  std::ostringstream os;
  os.precision(17);
  os << "{\"seq\":" << seq << ",\"plan_id\":" << plan_id << ",\"stamp\":" << stamp
     << ",\"waypoints\":[";
  for (int i = 0; i < plan.waypoints_size(); ++i) {
    const v1::Waypoint& w = plan.waypoints(i);
    os << (i ? "," : "") << "{\"x\":" << w.position().x() << ",\"y\":" << w.position().y()
       << ",\"z\":" << w.position().z() << ",\"roll\":" << w.roll() << "}";
  }
  os << "]}";
  return os.str();
}

}  // namespace

int Follow(client::Client* client, const v1::PlanRequest& base, const FollowOptions& o,
           std::string* error) {
  if (!(o.period > 0) || !(o.distance > 0)) {
    *error = "--replan-period and --replan-distance: must be > 0";
    return 2;
  }
  if (!base.has_goal()) {
    *error = "follow: a goal is needed (--goal or the request's goal)";
    return 2;
  }
  std::ifstream in(o.replay);
  if (!in) {
    *error = "--replay " + o.replay + ": cannot read";
    return 2;
  }
  Sink sink;
  if (!sink.Open(o.sink, error)) return 2;
  client::ReplanningSession session(client, base);
  const Eigen::Vector3d goal(base.goal().x(), base.goal().y(), base.goal().z());
  std::vector<Eigen::Vector3f> map;
  std::set<std::tuple<long, long, long>> occupied;
  int seq = 0, plan_id = 0, failures = 0, replans = 0, line_no = 0;
  double last_t = -1e300;
  Eigen::Vector3d last_position = Eigen::Vector3d::Constant(1e300);
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Record r;
    std::string why;
    if (!ParseRecord(line, &r, &why)) {
      *error = "--replay " + o.replay + ":" + std::to_string(line_no) + ": " + why;
      return 2;
    }
    for (const Eigen::Vector3f& p : r.points) {
      const auto key = std::make_tuple(std::lround(p.x() / 0.05f), std::lround(p.y() / 0.05f),
                                       std::lround(p.z() / 0.05f));
      if (occupied.insert(key).second) map.push_back(p);
    }
    const bool due = r.t - last_t >= o.period || (r.position - last_position).norm() >= o.distance;
    if (!due) continue;
    last_t = r.t;
    last_position = r.position;
    ++replans;
    v1::PlanResponse resp;
    const grpc::Status st = session.Plan(r.position, r.orientation, goal, map, nullptr, &resp);
    std::string reason;
    if (!st.ok()) {
      reason =
          "server: " + std::to_string(static_cast<int>(st.error_code())) + " " + st.error_message();
    } else if (resp.trajectory_size() == 0) {
      reason = v1::PlanResponse::Outcome_Name(resp.outcome()) + ": " + resp.reason();
    }
    if (!reason.empty()) {
      ++failures;
      std::fprintf(stderr, "aquavis follow: t=%.2f replan failed (%s); %s\n", r.t, reason.c_str(),
                   plan_id > 0 ? ("keeping plan " + std::to_string(plan_id)).c_str()
                               : "no safe plan yet, nothing sent");
      continue;
    }
    ++plan_id;
    if (!sink.Send(Message(++seq, plan_id, r.t, resp))) {
      std::fprintf(stderr, "aquavis follow: the sink %s stopped accepting messages\n",
                   o.sink.c_str());
      return plan_id > 1 ? 3 : 4;
    }
    std::fprintf(stderr,
                 "aquavis follow: t=%.2f plan %d sent (%s, M %.3f, %d waypoints, %zu map points)\n",
                 r.t, plan_id, v1::PlanResponse::Outcome_Name(resp.outcome()).c_str(),
                 resp.metrics().m(), resp.waypoints_size(), map.size());
  }
  std::fprintf(stderr, "aquavis follow: %d replans, %d safe plans sent, %d failed\n", replans,
               plan_id, failures);
  if (plan_id == 0) return 4;
  return failures > 0 ? 3 : 0;
}

}  // namespace aquavis::cli
