// aquavis: the command-line client of aquavis-server.
//
//   aquavis plan     [connection] (--request FILE.json | --start X,Y,Z[,ROLL,PITCH,YAW] --goal
//   X,Y,Z
//                    [--obstacles F.pcd|F.ply] [--features F.pcd|F.ply] [--voxel-size M]
//                    [--robot PRESET|ROBOT.json] [--aquanav] [--states N] [--budget S]
//                    [--memory MEMORY.json]) [--out FILE.json] [--csv FILE] [--svg DIR]
//   aquavis extract  [connection] (--request FILE.json | --features F.pcd|F.ply) [--out FILE.json]
//   aquavis evaluate [connection] --request FILE.json [--out FILE.json]
//   aquavis health   [connection]
//   aquavis follow   [connection] --replay ODOMETRY.jsonl [--sink udp:H:P|tcp:H:P|stdout]
//                    [--replan-period S] [--replan-distance M] [plan flags: --goal, --request, ...]
//                    (client/cli/follow.h: file format, messages, exit status)
// connection: --server HOST:PORT (repeatable: round-robin), --deadline SECONDS (default 30),
//             --tls-ca F [--tls-cert F --tls-key F] [--tls-server-name NAME]
//
// Requests and responses are protobuf's JSON mapping of proto/aquavis/v1/*.proto. A server error
// prints "aquavis: CODE: message" on one line and exits 1; bad flags or files name the flag or
// file and exit 2.
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "aquavis/client/client.h"
#include "aquavis/v1/eigen_conversions.h"
#include "aquavis/v1/status_names.h"
#include "cloud_files.h"
#include "follow.h"
#include "svg.h"

namespace {

namespace v1 = aquavis::v1;

struct Args {
  std::string command;
  std::multimap<std::string, std::string> values;
  bool Has(const std::string& k) const { return values.count(k) > 0; }
  std::string Get(const std::string& k, const std::string& d = "") const {
    auto it = values.find(k);
    return it == values.end() ? d : it->second;
  }
  std::vector<std::string> All(const std::string& k) const {
    std::vector<std::string> out;
    for (auto [a, b] = values.equal_range(k); a != b; ++a) out.push_back(a->second);
    return out;
  }
};

const char* kFlags[] = {"--server",
                        "--deadline",
                        "--tls-ca",
                        "--tls-cert",
                        "--tls-key",
                        "--tls-server-name",
                        "--request",
                        "--start",
                        "--goal",
                        "--obstacles",
                        "--features",
                        "--voxel-size",
                        "--robot",
                        "--states",
                        "--budget",
                        "--memory",
                        "--out",
                        "--csv",
                        "--svg",
                        "--replay",
                        "--sink",
                        "--replan-period",
                        "--replan-distance"};
const char* kSwitches[] = {"--aquanav"};

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "aquavis: %s\n(usage: see the comment at the top of client/cli/main.cc "
               "or the README)\n",
               error.c_str());
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  Args a;
  if (argc < 2) Usage("a command is needed: plan, extract, evaluate or health");
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string f = argv[i];
    bool known = false;
    for (const char* s : kSwitches) {
      if (f == s) a.values.emplace(f, "1"), known = true;
    }
    for (const char* k : kFlags) {
      if (f == k) {
        if (i + 1 >= argc) Usage(f + ": needs a value");
        a.values.emplace(f, argv[++i]);
        known = true;
      }
    }
    if (!known) Usage(f + ": unknown flag");
  }
  return a;
}

std::string ReadFile(const std::string& flag, const std::string& path) {
  std::ifstream in(path);
  if (!in) Usage(flag + " " + path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void ParseJson(const std::string& flag, const std::string& path, google::protobuf::Message* m) {
  const auto st = google::protobuf::util::JsonStringToMessage(ReadFile(flag, path), m);
  if (!st.ok()) Usage(flag + " " + path + ": not a " + m->GetTypeName() + ": " + st.ToString());
}

std::vector<double> Numbers(const std::string& flag, const std::string& s, std::size_t lo,
                            std::size_t hi) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x)) {
      std::string msg = flag;
      msg += ": not a number: '";
      msg += item;
      msg += "'";
      Usage(msg);
    }
    v.push_back(x);
  }
  if (v.size() < lo || v.size() > hi) {
    Usage(flag + ": expected " + std::to_string(lo) +
          (lo == hi ? "" : " to " + std::to_string(hi)) + " comma-separated numbers, got '" + s +
          "'");
  }
  return v;
}

std::string Cloud(const std::string& flag, const std::string& path) {
  std::vector<Eigen::Vector3f> points;
  std::string error;
  if (!aquavis::cli::ReadCloud(path, &points, &error)) Usage(flag + " " + error);
  return v1::PackCloud(points);
}

std::unique_ptr<aquavis::client::Client> Connect(const Args& a) {
  aquavis::client::ClientOptions o;
  const auto servers = a.All("--server");
  if (!servers.empty()) o.servers = servers;
  if (a.Has("--deadline")) o.deadline = Numbers("--deadline", a.Get("--deadline"), 1, 1)[0];
  o.ca_file = a.Get("--tls-ca");
  o.cert_file = a.Get("--tls-cert");
  o.key_file = a.Get("--tls-key");
  o.server_name = a.Get("--tls-server-name");
  std::string error;
  auto c = aquavis::client::Client::Create(o, &error);
  if (!c) Usage(error);
  return c;
}

int Fail(const grpc::Status& st) {
  const char* code = aquavis::v1::CodeName(st.error_code());
  std::fprintf(stderr, "aquavis: %s: %s\n", code, st.error_message().c_str());
  return 1;
}

void Output(const Args& a, const google::protobuf::Message& m) {
  std::string json;
  google::protobuf::util::JsonPrintOptions o;
  o.add_whitespace = true;
  google::protobuf::util::MessageToJsonString(m, &json, o);
  if (!a.Has("--out")) {
    std::fputs(json.c_str(), stdout);
    return;
  }
  std::ofstream f(a.Get("--out"));
  f << json;
  if (!f) Usage("--out " + a.Get("--out") + ": cannot write");
}

v1::PlanRequest PlanRequestFromFlags(const Args& a) {
  v1::PlanRequest r;
  if (a.Has("--request")) ParseJson("--request", a.Get("--request"), &r);
  if (a.Has("--start")) {
    const auto s = Numbers("--start", a.Get("--start"), 3, 6);
    const Eigen::Quaterniond q = s.size() == 6
                                     ? Eigen::AngleAxisd(s[5], Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(s[4], Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(s[3], Eigen::Vector3d::UnitX())
                                     : Eigen::Quaterniond::Identity();
    *r.mutable_start() = v1::ToProto(Eigen::Vector3d(s[0], s[1], s[2]), q);
  }
  if (a.Has("--goal")) {
    const auto g = Numbers("--goal", a.Get("--goal"), 3, 3);
    *r.mutable_goal() = v1::ToProto(Eigen::Vector3d(g[0], g[1], g[2]));
  }
  if (a.Has("--obstacles")) {
    r.mutable_scene()->mutable_obstacle_cloud()->set_xyz(
        Cloud("--obstacles", a.Get("--obstacles")));
  }
  if (a.Has("--features")) {
    r.mutable_scene()->mutable_feature_cloud()->set_xyz(Cloud("--features", a.Get("--features")));
  }
  if (a.Has("--voxel-size")) {
    r.mutable_scene()->set_voxel_size(Numbers("--voxel-size", a.Get("--voxel-size"), 1, 1)[0]);
  }
  if (a.Has("--robot")) {
    const std::string robot = a.Get("--robot");
    if (robot.size() > 5 && robot.compare(robot.size() - 5, 5, ".json") == 0) {
      ParseJson("--robot", robot, r.mutable_robot());
    } else {
      r.mutable_robot()->set_preset(robot);  // the server names unknown presets
    }
  }
  if (a.Has("--aquanav")) r.mutable_options()->set_aquanav_mode(true);
  if (a.Has("--states")) {
    r.mutable_options()->set_states(
        static_cast<int>(Numbers("--states", a.Get("--states"), 1, 1)[0]));
  }
  if (a.Has("--budget")) {
    r.mutable_options()->set_time_budget(Numbers("--budget", a.Get("--budget"), 1, 1)[0]);
  }
  if (a.Has("--memory")) ParseJson("--memory", a.Get("--memory"), r.mutable_memory());
  return r;
}

int PlanCommand(const Args& a) {
  const v1::PlanRequest req = PlanRequestFromFlags(a);
  auto client = Connect(a);
  v1::PlanResponse resp;
  const grpc::Status st = client->Plan(req, &resp);
  if (!st.ok()) return Fail(st);
  Output(a, resp);
  if (a.Has("--csv")) {
    std::ofstream f(a.Get("--csv"));
    f << "index,time,x,y,z,roll\n";
    for (int i = 0; i < resp.waypoints_size(); ++i) {
      const v1::Waypoint& w = resp.waypoints(i);
      f << i << "," << (i < resp.trajectory_size() ? resp.trajectory(i).time() : 0.0) << ","
        << w.position().x() << "," << w.position().y() << "," << w.position().z() << "," << w.roll()
        << "\n";
    }
    if (!f) Usage("--csv " + a.Get("--csv") + ": cannot write");
  }
  if (a.Has("--svg")) {
    std::string error;
    if (!aquavis::cli::WriteSvg(req, resp, a.Get("--svg"), &error)) Usage("--svg " + error);
  }
  std::fprintf(stderr, "aquavis: %s, M %.3f, length %.2f m, min clearance %.3f m, %.1f ms\n",
               v1::PlanResponse::Outcome_Name(resp.outcome()).c_str(), resp.metrics().m(),
               resp.metrics().path_length(), resp.metrics().min_segment_clearance(),
               resp.timings().total() * 1e3);
  return 0;
}

int ExtractCommand(const Args& a) {
  v1::ExtractObjectivesRequest req;
  if (a.Has("--request")) ParseJson("--request", a.Get("--request"), &req);
  if (a.Has("--features"))
    req.mutable_features()->set_xyz(Cloud("--features", a.Get("--features")));
  if (a.Has("--memory")) ParseJson("--memory", a.Get("--memory"), req.mutable_memory());
  auto client = Connect(a);
  v1::ExtractObjectivesResponse resp;
  const grpc::Status st = client->ExtractObjectives(req, &resp);
  if (!st.ok()) return Fail(st);
  Output(a, resp);
  return 0;
}

int EvaluateCommand(const Args& a) {
  if (!a.Has("--request")) Usage("evaluate: --request FILE.json is needed");
  v1::EvaluateTrajectoryRequest req;
  ParseJson("--request", a.Get("--request"), &req);
  auto client = Connect(a);
  v1::EvaluateTrajectoryResponse resp;
  const grpc::Status st = client->EvaluateTrajectory(req, &resp);
  if (!st.ok()) return Fail(st);
  Output(a, resp);
  return 0;
}

int FollowCommand(const Args& a) {
  const v1::PlanRequest base = PlanRequestFromFlags(a);
  aquavis::cli::FollowOptions o;
  if (!a.Has("--replay")) Usage("follow: --replay FILE is needed");
  o.replay = a.Get("--replay");
  o.sink = a.Get("--sink", "stdout");
  if (a.Has("--replan-period"))
    o.period = Numbers("--replan-period", a.Get("--replan-period"), 1, 1)[0];
  if (a.Has("--replan-distance")) {
    o.distance = Numbers("--replan-distance", a.Get("--replan-distance"), 1, 1)[0];
  }
  auto client = Connect(a);
  std::string error;
  const int code = aquavis::cli::Follow(client.get(), base, o, &error);
  if (code == 2) Usage(error);
  return code;
}

int HealthCommand(const Args& a) {
  auto client = Connect(a);
  std::string status;
  const grpc::Status st = client->Health(&status);
  if (!st.ok()) return Fail(st);
  std::printf("%s\n", status.c_str());
  return status == "SERVING" ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = Parse(argc, argv);
  if (a.command == "plan") return PlanCommand(a);
  if (a.command == "extract") return ExtractCommand(a);
  if (a.command == "evaluate") return EvaluateCommand(a);
  if (a.command == "health") return HealthCommand(a);
  if (a.command == "follow") return FollowCommand(a);
  Usage("unknown command '" + a.command + "' (plan, extract, evaluate, health, follow)");
}
