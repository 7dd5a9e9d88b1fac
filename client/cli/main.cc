// aquavis: the command-line client of aquavis-server. `aquavis --help` lists the commands,
// `aquavis COMMAND --help` their flags (each command's flag table below is the one source of its
// parsing, its help, the man page and the bash completion); `aquavis --help-all` prints them all.
//
// Requests and responses are protobuf's JSON mapping of proto/aquavis/v1/*.proto. A server error
// prints "aquavis: CODE: message" on one line and exits 1; bad flags or files name the flag or
// file on one line and exit 2.
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "aquavis/client/balancing_flag.h"
#include "aquavis/client/client.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/v1/eigen_conversions.h"
#include "aquavis/v1/status_names.h"
#include "cloud_files.h"
#include "completion.h"
#include "follow.h"
#include "html_viewer.h"
#include "svg.h"

namespace {

namespace v1 = aquavis::v1;
using aquavis::program::FlagTable;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The table of the command being run: usage errors found after parsing (an unreadable file, a bad
// JSON request) are reported through it, in the same one-line form as a bad flag.
const FlagTable* g_table = nullptr;

[[noreturn]] void Usage(const std::string& error) { g_table->Fail(error); }

struct Connection {
  std::vector<std::string> servers = aquavis::client::ClientOptions().servers;
  double deadline = aquavis::client::ClientOptions().deadline;
  aquavis::client::Balancing balancing = aquavis::client::ClientOptions().balancing;
  bool load_hints = aquavis::client::ClientOptions().load_hints;
  std::string ca, cert, key, server_name;
};

void AddConnectionFlags(FlagTable* t, Connection* c) {
  t->Strings("--server", &c->servers, "HOST:PORT",
             "a server; several: balanced by --balancing, UNAVAILABLE retried on the next")
      .Env("AQUAVIS_SERVER");
  aquavis::client::AddBalancingFlag(t, &c->balancing, &c->load_hints);
  t->Number("--deadline", &c->deadline, 0, 3600, true, "SECONDS", "deadline of each call")
      .Env("AQUAVIS_DEADLINE");
  t->String("--tls-ca", &c->ca, "FILE", "PEM CA of the servers' certificates: connect with TLS");
  t->String("--tls-cert", &c->cert, "FILE", "PEM client certificate (mTLS; needs --tls-key)");
  t->String("--tls-key", &c->key, "FILE", "PEM private key of --tls-cert");
  t->String("--tls-server-name", &c->server_name, "NAME",
            "name checked against the server certificate (e.g. localhost for 127.0.0.1)");
}

// A flag of 3 (or 3 to 6) comma-separated numbers.
aquavis::program::Flag& AddPoint(FlagTable* t, const std::string& name, std::size_t most,
                                 std::optional<std::vector<double>>* out,
                                 const std::string& value_name, const std::string& help) {
  const std::string type = most == 3 ? "3 comma-separated numbers, metres"
                                     : "3 or 6 comma-separated numbers, metres and radians";
  return t->Custom(name, value_name, type, help, [=](const std::string& v) {
    std::string error;
    std::vector<double> x;
    std::stringstream ss(v);
    std::string item;
    while (std::getline(ss, item, ',')) {
      char* end = nullptr;
      const double d = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !std::isfinite(d)) return "not a number: '" + item + "'";
      x.push_back(d);
    }
    if (x.size() != 3 && x.size() != most) return "expected " + type + ", got '" + v + "'";
    *out = x;
    return std::string();
  });
}

struct PlanFlags {
  std::optional<std::string> request, obstacles, features, robot, memory, free_points;
  std::optional<std::vector<double>> start, goal, scan_origin;
  std::optional<double> voxel_size, budget, noise_sigma, edge_margin, spot_size, observation_voxel;
  std::optional<long> states;
  bool aquanav = false, raw_map = false, open_surfaces = false;
};

void AddPlanFlags(FlagTable* t, PlanFlags* p) {
  t->String("--request", &p->request, "FILE",
            "a PlanRequest in protobuf JSON; the flags below override its fields");
  AddPoint(t, "--start", 6, &p->start, "X,Y,Z[,ROLL,PITCH,YAW]",
           "start pose (world frame; angles applied yaw, pitch, roll)");
  AddPoint(t, "--goal", 3, &p->goal, "X,Y,Z", "goal position (world frame)");
  t->String("--obstacles", &p->obstacles, "FILE", "obstacle cloud (.pcd or .ply)");
  t->String("--features", &p->features, "FILE", "feature cloud (.pcd or .ply)");
  t->Number("--voxel-size", &p->voxel_size, -kInf, kInf, false, "METRES",
            "voxel edge of the obstacle cloud; the server checks it (default: the request's, "
            "else the server's)");
  t->Number("--noise-sigma", &p->noise_sigma, -kInf, kInf, false, "METRES",
            "the obstacle sensor's noise (1 sigma): cloud boxes grow by noise_k times it "
            "(Scene.interpretation.noise_sigma; the server checks it)");
  t->Number("--edge-margin", &p->edge_margin, -kInf, kInf, false, "METRES",
            "grow the edges of mapped surfaces by this, for untextured spots over corners "
            "(Scene.interpretation.edge_margin; default 0)");
  t->Number("--spot-size", &p->spot_size, -kInf, kInf, false, "METRES",
            "the largest untextured spot the map may have: surfaces' rims keep more clearance "
            "and thin structures' ends continue by it (Scene.interpretation.spot_size; default "
            "0.5; 0: neither)");
  AddPoint(t, "--scan-origin", 3, &p->scan_origin, "X,Y,Z",
           "the obstacle cloud was seen from here: one Scene.observations scan over all of it, "
           "and the response says how much of the plan lies where no ray reached (unknown space)");
  t->String("--free-points", &p->free_points, "FILE",
            "points in observed free water (.pcd or .ply; an occupancy map's free cells): "
            "Scene.observations.free_points");
  t->Number("--observation-voxel", &p->observation_voxel, -kInf, kInf, false, "METRES",
            "cell edge of the unknown-space statement (Scene.observations.voxel_size; default "
            "0.2; the server checks it)");
  t->Switch("--raw-map", &p->raw_map,
            "plan against every point's voxel as it is: no isolated points dropped, no holes "
            "closed (Scene.interpretation.enabled = false)");
  t->Switch("--no-close-surfaces", &p->open_surfaces,
            "keep the map's dents and slits up to two voxels across open (only single-voxel "
            "gaps closed; Scene.interpretation.close_surfaces = false)");
  // The presets' names are the planner's RobotPresetNames() (the CLI links no planner;
  // CliTest.TheRobotFlagCompletesThePlannersPresets checks they agree).
  t->String("--robot", &p->robot, "PRESET|FILE",
            "a preset name (aqua2, aqua2_dual) or a RobotConfig in protobuf JSON (*.json)")
      .Choices({"aqua2", "aqua2_dual"});
  t->Switch("--aquanav", &p->aquanav, "plan as AquaNav (no visibility cost)");
  t->Int("--states", &p->states, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(),
         "N", "states of the trajectory; the server checks it (default: the request's, else 30)");
  t->Number("--budget", &p->budget, -kInf, kInf, false, "SECONDS",
            "planning time budget; the server checks it (default: the request's, else the "
            "server's --default-budget)");
  t->String("--memory", &p->memory, "FILE",
            "an ObjectiveMemory in protobuf JSON (from a previous response)");
}

struct OutputFlags {
  std::optional<std::string> out, csv, svg, html, title;
  bool compare = false;
};

void AddOutputFlags(FlagTable* t, OutputFlags* o, bool pictures) {
  t->String("--out", &o->out, "FILE", "write the response (protobuf JSON) here, not to stdout");
  if (!pictures) return;
  t->String("--csv", &o->csv, "FILE", "write the waypoints as CSV (index,time,x,y,z,roll)");
  t->String("--svg", &o->svg, "DIR",
            "write top and side views and the visibility chart as SVG (axes in metres, legend)");
  t->String("--html", &o->html, "FILE",
            "write a self-contained 3D viewer of the plan (scene, objectives, bodies, frusta, "
            "metrics; no network needed to view it)");
  t->Switch("--compare", &o->compare,
            "also plan the other mode (AquaNav for an AquaVis request, and the reverse) and "
            "overlay it, dashed, in the pictures; its summary line on stderr too");
  t->String("--title", &o->title, "TEXT",
            "the scene's name in the pictures' titles (default: the --request file's name)");
}

void ServerExitCodes(FlagTable* t) {
  t->ExitCode(0, "an answer (any planning outcome)");
  t->ExitCode(1,
              "the server answered with an error, or could not be reached: "
              "\"aquavis: CODE: message\" on stderr");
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

std::string Cloud(const std::string& flag, const std::string& path) {
  std::vector<Eigen::Vector3f> points;
  std::string error;
  if (!aquavis::cli::ReadCloud(path, &points, &error)) Usage(flag + " " + error);
  return v1::PackCloud(points);
}

std::unique_ptr<aquavis::client::Client> Connect(const Connection& c) {
  aquavis::client::ClientOptions o;
  o.servers = c.servers;
  o.deadline = c.deadline;
  o.balancing = c.balancing;
  o.load_hints = c.load_hints;
  o.ca_file = c.ca;
  o.cert_file = c.cert;
  o.key_file = c.key;
  o.server_name = c.server_name;
  grpc::Status error;
  auto client = aquavis::client::Client::Create(o, &error);
  if (!client) Usage(error.error_message());
  return client;
}

int Fail(const grpc::Status& st) {
  std::fprintf(stderr, "aquavis: %s: %s\n", aquavis::v1::CodeName(st.error_code()),
               st.error_message().c_str());
  return 1;
}

void Output(const OutputFlags& o, const google::protobuf::Message& m) {
  std::string json;
  google::protobuf::util::JsonPrintOptions p;
  p.add_whitespace = true;
  google::protobuf::util::MessageToJsonString(m, &json, p);
  if (!o.out) {
    std::fputs(json.c_str(), stdout);
    return;
  }
  std::ofstream f(*o.out);
  f << json;
  if (!f) Usage("--out " + *o.out + ": cannot write");
}

void ObservationsFromFlags(const PlanFlags& p, v1::Scene* scene) {
  if (!p.scan_origin && !p.free_points && !p.observation_voxel) return;
  v1::Observations* obs = scene->mutable_observations();
  if (p.scan_origin) {
    const std::size_t points = scene->obstacle_cloud().xyz().size() / 12;
    if (points == 0) Usage("--scan-origin: needs an obstacle cloud (--obstacles or --request)");
    const std::vector<double>& o = *p.scan_origin;
    v1::SensorScan* scan = obs->add_scans();
    *scan->mutable_origin() = v1::ToProto(Eigen::Vector3d(o[0], o[1], o[2]));
    scan->set_first_point(0);
    scan->set_point_count(points);
  }
  if (p.free_points) obs->mutable_free_points()->set_xyz(Cloud("--free-points", *p.free_points));
  if (p.observation_voxel) obs->set_voxel_size(*p.observation_voxel);
}

v1::PlanRequest PlanRequestFromFlags(const PlanFlags& p) {
  v1::PlanRequest r;
  if (p.request) ParseJson("--request", *p.request, &r);
  if (p.start) {
    const std::vector<double>& s = *p.start;
    const Eigen::Quaterniond q = s.size() == 6
                                     ? Eigen::AngleAxisd(s[5], Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(s[4], Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(s[3], Eigen::Vector3d::UnitX())
                                     : Eigen::Quaterniond::Identity();
    *r.mutable_start() = v1::ToProto(Eigen::Vector3d(s[0], s[1], s[2]), q);
  }
  if (p.goal) {
    const std::vector<double>& g = *p.goal;
    *r.mutable_goal() = v1::ToProto(Eigen::Vector3d(g[0], g[1], g[2]));
  }
  if (p.obstacles) {
    r.mutable_scene()->mutable_obstacle_cloud()->set_xyz(Cloud("--obstacles", *p.obstacles));
  }
  if (p.features) {
    r.mutable_scene()->mutable_feature_cloud()->set_xyz(Cloud("--features", *p.features));
  }
  if (p.voxel_size) r.mutable_scene()->set_voxel_size(*p.voxel_size);
  v1::MapInterpretation* map = r.mutable_scene()->mutable_interpretation();
  if (p.noise_sigma) map->set_noise_sigma(*p.noise_sigma);
  if (p.edge_margin) map->set_edge_margin(*p.edge_margin);
  if (p.spot_size) map->set_spot_size(*p.spot_size);
  if (p.raw_map) map->set_enabled(false);
  if (p.open_surfaces) map->set_close_surfaces(false);
  ObservationsFromFlags(p, r.mutable_scene());
  if (p.robot) {
    const std::string& robot = *p.robot;
    if (robot.size() > 5 && robot.compare(robot.size() - 5, 5, ".json") == 0) {
      ParseJson("--robot", robot, r.mutable_robot());
    } else {
      r.mutable_robot()->set_preset(robot);  // the server names unknown presets
    }
  }
  if (p.aquanav) r.mutable_options()->set_aquanav_mode(true);
  if (p.states) r.mutable_options()->set_states(static_cast<int>(*p.states));
  if (p.budget) r.mutable_options()->set_time_budget(*p.budget);
  if (p.memory) ParseJson("--memory", *p.memory, r.mutable_memory());
  return r;
}

void WriteCsv(const std::string& path, const v1::PlanResponse& resp) {
  std::ofstream f(path);
  f << "index,time,x,y,z,roll\n";
  for (int i = 0; i < resp.waypoints_size(); ++i) {
    const v1::Waypoint& w = resp.waypoints(i);
    f << i << "," << (i < resp.trajectory_size() ? resp.trajectory(i).time() : 0.0) << ","
      << w.position().x() << "," << w.position().y() << "," << w.position().z() << "," << w.roll()
      << "\n";
  }
  if (!f) Usage("--csv " + path + ": cannot write");
}

// A subcommand: its flag table (the one source of its parsing and help) and the values it binds.
class Command {
 public:
  Command(const std::string& name, const std::string& summary)
      : table("aquavis " + name, summary) {}
  virtual ~Command() = default;
  Command(const Command&) = delete;
  Command& operator=(const Command&) = delete;
  virtual int Run() = 0;
  FlagTable table;
};

class PlanCommand : public Command {
 public:
  PlanCommand() : Command("plan", "Plan a trajectory (objectives, memory update, optimization).") {
    AddConnectionFlags(&table, &c_);
    AddPlanFlags(&table, &p_);
    AddOutputFlags(&table, &o_, true);
    ServerExitCodes(&table);
    table.Section("Output",
                  "The PlanResponse on stdout (or --out); one summary line on stderr: "
                  "outcome, M, length, clearance, time, and the server's version.");
  }
  int Run() override {
    const v1::PlanRequest req = PlanRequestFromFlags(p_);
    auto client = Connect(c_);
    v1::PlanResponse resp;
    aquavis::client::CallInfo info;
    const grpc::Status st = client->Plan(req, &resp, std::nullopt, &info);
    if (!st.ok()) return Fail(st);
    Output(o_, resp);
    if (o_.csv) WriteCsv(*o_.csv, resp);
    Summary("", resp, info);
    v1::PlanResponse other;
    aquavis::cli::PictureOptions pictures;
    pictures.title = o_.title ? *o_.title : SceneName(p_);
    if (o_.compare) {
      v1::PlanRequest flipped = req;
      flipped.mutable_options()->set_aquanav_mode(!req.options().aquanav_mode());
      const grpc::Status st2 = client->Plan(flipped, &other, std::nullopt, &info);
      if (!st2.ok()) return Fail(st2);
      Summary(flipped.options().aquanav_mode() ? "compare, AquaNav: " : "compare, AquaVis: ", other,
              info);
      pictures.compare = &other;
    }
    if (o_.svg) {
      std::string error;
      if (!aquavis::cli::WriteSvg(req, resp, *o_.svg, pictures, &error)) Usage("--svg " + error);
    }
    if (o_.html) {
      std::string error;
      if (!aquavis::cli::WriteHtml(req, resp, *o_.html, pictures, &error)) {
        Usage("--html " + error);
      }
    }
    return 0;
  }

  static std::string SceneName(const PlanFlags& p) {
    if (!p.request) return "plan";
    std::string name = p.request->substr(p.request->find_last_of('/') + 1);
    const std::size_t dot = name.find('.');
    return dot == 0 || dot == std::string::npos ? name : name.substr(0, dot);
  }

  static std::string Fixed(double v, int digits) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
  }

  static void Summary(const char* what, const v1::PlanResponse& resp,
                      const aquavis::client::CallInfo& info) {
    std::string map;
    if (resp.map().interpreted()) {
      const v1::MapReport& m = resp.map();
      map = "; map: " + std::to_string(m.points_in()) + " points, " +
            std::to_string(m.points_isolated()) + " isolated dropped, " +
            std::to_string(m.voxels_surface_closed()) + " voxels closing surfaces, " +
            std::to_string(m.voxels_closed()) + " voxels closed, spacing " + Fixed(m.spacing(), 3) +
            " m, margin " + Fixed(m.margin(), 3) + " m, " + std::to_string(m.voxels_rims()) +
            " rim voxels +" + Fixed(m.rim_margin(), 3) + " m, " +
            std::to_string(m.voxels_line_ends()) + " voxels continuing thin ends";
    }
    if (resp.unknown().measured()) {
      const v1::UnknownSpace& u = resp.unknown();
      map += "; unknown space: " + Fixed(100 * u.overall(), 1) + "% of the swept volume";
      if (u.worst_segment() >= 0) {
        map += ", worst segment " + std::to_string(u.worst_segment()) + " at " +
               Fixed(100 * u.worst(), 1) + "%";
      }
    }
    std::fprintf(stderr,
                 "aquavis: %s%s, M %.3f, length %.2f m, min clearance %.3f m, %.1f ms "
                 "(aquavis-server %s)%s\n",
                 what, v1::PlanResponse::Outcome_Name(resp.outcome()).c_str(), resp.metrics().m(),
                 resp.metrics().path_length(), resp.metrics().min_segment_clearance(),
                 resp.timings().total() * 1e3,
                 info.server_version.empty() ? "version unknown" : info.server_version.c_str(),
                 map.c_str());
  }

 private:
  Connection c_;
  PlanFlags p_;
  OutputFlags o_;
};

class ExtractCommand : public Command {
 public:
  ExtractCommand()
      : Command("extract", "Extract visual objectives (DBSCAN and the memory update) only.") {
    AddConnectionFlags(&table, &c_);
    table.String("--request", &request_, "FILE", "an ExtractObjectivesRequest in protobuf JSON");
    table.String("--features", &features_, "FILE",
                 "feature cloud (.pcd or .ply); overrides the request's");
    table.String("--memory", &memory_, "FILE", "an ObjectiveMemory in protobuf JSON");
    AddOutputFlags(&table, &o_, false);
    ServerExitCodes(&table);
  }
  int Run() override {
    v1::ExtractObjectivesRequest req;
    if (request_) ParseJson("--request", *request_, &req);
    if (features_) req.mutable_features()->set_xyz(Cloud("--features", *features_));
    if (memory_) ParseJson("--memory", *memory_, req.mutable_memory());
    auto client = Connect(c_);
    v1::ExtractObjectivesResponse resp;
    const grpc::Status st = client->ExtractObjectives(req, &resp);
    if (!st.ok()) return Fail(st);
    Output(o_, resp);
    return 0;
  }

 private:
  Connection c_;
  std::optional<std::string> request_, features_, memory_;
  OutputFlags o_;
};

class EvaluateCommand : public Command {
 public:
  EvaluateCommand()
      : Command("evaluate", "Score a trajectory you supply: M, visibility, clearance, length.") {
    AddConnectionFlags(&table, &c_);
    table.String("--request", &request_, "FILE",
                 "an EvaluateTrajectoryRequest in protobuf JSON (needed)");
    AddOutputFlags(&table, &o_, false);
    ServerExitCodes(&table);
  }
  int Run() override {
    if (request_.empty()) Usage("--request: needed (an EvaluateTrajectoryRequest FILE)");
    v1::EvaluateTrajectoryRequest req;
    ParseJson("--request", request_, &req);
    auto client = Connect(c_);
    v1::EvaluateTrajectoryResponse resp;
    const grpc::Status st = client->EvaluateTrajectory(req, &resp);
    if (!st.ok()) return Fail(st);
    Output(o_, resp);
    return 0;
  }

 private:
  Connection c_;
  std::string request_;
  OutputFlags o_;
};

class FollowCommand : public Command {
 public:
  FollowCommand()
      : Command("follow",
                "Replan from replayed odometry and clouds; send each safe plan to the follower.") {
    AddConnectionFlags(&table, &c_);
    AddPlanFlags(&table, &p_);
    table.String("--replay", &f_.replay, "FILE",
                 "odometry and clouds, one JSON object per line (needed; format: "
                 "client/cli/follow.h)");
    table.String("--sink", &f_.sink, "udp:HOST:PORT|tcp:HOST:PORT|stdout", "where plans go");
    table.Number("--replan-period", &f_.period, 0, kInf, true, "SECONDS",
                 "replan when this much record time has passed since the last plan");
    table.Number("--replan-distance", &f_.distance, 0, kInf, true, "METRES",
                 "replan when the vehicle has moved this far since the last plan");
    table.ExitCode(0, "every replan succeeded");
    table.ExitCode(3, "some replans failed, but a safe plan was delivered");
    table.ExitCode(4, "no safe plan was ever delivered");
  }
  int Run() override {
    if (f_.replay.empty()) Usage("--replay: needed (an odometry FILE)");
    const v1::PlanRequest base = PlanRequestFromFlags(p_);
    auto client = Connect(c_);
    std::string error;
    const int code = aquavis::cli::Follow(client.get(), base, f_, &error);
    if (code == 2) Usage(error);
    return code;
  }

 private:
  Connection c_;
  PlanFlags p_;
  aquavis::cli::FollowOptions f_;
};

class HealthCommand : public Command {
 public:
  HealthCommand() : Command("health", "Ask a server's grpc.health.v1 service; print its status.") {
    AddConnectionFlags(&table, &c_);
    table.ExitCode(0, "SERVING");
    table.ExitCode(1, "not SERVING, or the server could not be reached");
  }
  int Run() override {
    auto client = Connect(c_);
    std::string status;
    const grpc::Status st = client->Health(&status);
    if (!st.ok()) return Fail(st);
    std::printf("%s\n", status.c_str());
    return status == "SERVING" ? 0 : 1;
  }

 private:
  Connection c_;
};

const std::vector<std::pair<std::string, std::string>> kCommands = {
    {"plan", "plan a trajectory"},
    {"extract", "extract visual objectives only"},
    {"evaluate", "score a trajectory you supply"},
    {"health", "ask a server whether it is serving"},
    {"follow", "replan from odometry and feed the waypoint follower"},
    {"completion", "print the bash completion script: source <(aquavis completion bash)"},
};

std::unique_ptr<Command> MakeCommand(const std::string& name);

class CompletionCommand : public Command {
 public:
  CompletionCommand() : Command("completion", "Print the bash completion script of aquavis.") {
    table.Positional("SHELL", &shell_, "the shell; only bash");
    table.ExitCode(0, "the script is on stdout");
  }
  int Run() override {
    if (shell_ != "bash") Usage("SHELL: only bash is supported, got '" + shell_ + "'");
    std::vector<aquavis::cli::CompletionCommand> commands;
    commands.reserve(kCommands.size());
    for (const auto& [name, summary] : kCommands) {
      commands.push_back({name, MakeCommand(name)->table.flags()});
    }
    std::fputs(aquavis::cli::BashCompletion("aquavis", commands).c_str(), stdout);
    return 0;
  }

 private:
  std::string shell_;
};

std::unique_ptr<Command> MakeCommand(const std::string& name) {
  if (name == "plan") return std::make_unique<PlanCommand>();
  if (name == "extract") return std::make_unique<ExtractCommand>();
  if (name == "evaluate") return std::make_unique<EvaluateCommand>();
  if (name == "health") return std::make_unique<HealthCommand>();
  if (name == "follow") return std::make_unique<FollowCommand>();
  return std::make_unique<CompletionCommand>();
}

}  // namespace

int main(int argc, char** argv) {
  FlagTable top("aquavis",
                "The command-line client of aquavis-server (aquavis.v1.PlannerService).");
  std::string name;
  std::vector<std::string> rest;
  bool help_all = false;
  top.Commands(kCommands, &name, &rest);
  top.Switch("--help-all", &help_all, "print this help and every command's, and exit");
  top.ExitCode(0, "success (each command's exit codes: aquavis COMMAND --help)");
  top.ExitCode(1, "the server answered with an error, or could not be reached");
  top.Section("Examples",
              "aquavis plan --request pillars.json --svg pics/\n"
              "aquavis plan --start 0,0,0 --goal 12,0,0 --obstacles map.pcd --features f.ply\n"
              "aquavis health --server a:50051 --server b:50051");
  // Every command's table in the man page and --help-all.
  std::vector<std::unique_ptr<Command>> all;
  std::vector<const FlagTable*> tables;
  tables.reserve(kCommands.size());
  for (const auto& c : kCommands) tables.push_back(&all.emplace_back(MakeCommand(c.first))->table);
  top.Nested(tables);
  g_table = &top;
  top.ParseOrExit(argc, argv);  // stops at the command: `rest` is the command's
  if (help_all) {
    std::fputs(top.HelpAll().c_str(), stdout);
    return 0;
  }
  if (name.empty()) top.Fail("a command is needed (plan, extract, evaluate, health, follow, ...)");
  std::unique_ptr<Command> command = MakeCommand(name);
  g_table = &command->table;
  std::vector<char*> args = {argv[0]};
  for (std::string& r : rest) args.push_back(r.data());
  command->table.ParseOrExit(static_cast<int>(args.size()), args.data());
  return command->Run();
}
