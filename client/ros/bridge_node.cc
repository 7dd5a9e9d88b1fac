// aquavis_ros_bridge: the ROS 1 node between a vehicle's navigation stack and the planning
// service. It subscribes to
//   odom            nav_msgs/Odometry       the vehicle's pose (in ~frame_id, or in a frame tf
//                                           relates to it)
//   map/obstacles   sensor_msgs/PointCloud2 the obstacle map (each message replaces the last)
//   map/features    sensor_msgs/PointCloud2 the feature map; never received: the obstacle map is
//                                           used (the paper's setting, one stereo-VIO map)
//   goal            geometry_msgs/PoseStamped the goal position (its orientation is not used)
//   map/free_space  sensor_msgs/PointCloud2 optional: points in observed free water (an occupancy
//                                           map's free cells), sent as scene.observations
//                                           .free_points; with ~obstacles_are_scans each obstacle
//                                           message is also one scan from the odometry position
//                                           at its arrival. Either makes every response say how
//                                           much of the plan lies where no sensor looked
//                                           (diagnostics unknown_overall, unknown_worst).
// replans through the client library's ReplanningSession (the objective memory carried from
// plan to plan) at a new goal, every ~period seconds and after ~replan_distance metres, and
// publishes ~plan, ~waypoints, ~markers (latched) and /diagnostics (ros_messages.h says what each
// holds). A failed or unsafe plan publishes nothing but its diagnostics: the follower keeps the
// last safe plan. A plan is asked for synchronously in the node's one spinner thread: messages
// arriving meanwhile wait (queues of one keep only the newest odometry, map and goal), and the
// call is bounded by ~deadline. Parameters: bridge_options.h; the launch file:
// launch/aquavis_ros_bridge.launch.
// Inputs in another frame than ~frame_id are brought into it through tf2 (bridge_options.h).
// Invalid parameters end the node at start with "~<param>: <reason>" and exit status 2.
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <google/protobuf/util/json_util.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "aquavis/client/replanning_session.h"
#include "aquavis/program/build_info.h"
#include "aquavis/v1/eigen_conversions.h"
#include "aquavis/v1/status_names.h"
#include "bridge_options.h"
#include "ros_messages.h"

namespace aquavis::ros_bridge {
namespace {

using diagnostic_msgs::DiagnosticStatus;

constexpr char kUsage[] =
    "Usage: aquavis_ros_bridge [__name:=NAME] [_PARAM:=VALUE ...]\n"
    "  or:  roslaunch aquavis_ros_bridge aquavis_ros_bridge.launch server:=HOST:PORT ...\n"
    "The ROS 1 node between a vehicle's navigation stack and aquavis-server: subscribes to odom,\n"
    "map/obstacles, map/features, goal and map/free_space; replans at a new goal, every ~period\n"
    "seconds and after ~replan_distance metres; publishes ~plan, ~waypoints, ~markers and\n"
    "/diagnostics (statuses 'aquavis_ros_bridge: plan' and 'aquavis_ros_bridge: input', every\n"
    "~diagnostics_period seconds and at each change).\n\n"
    "Private parameters (defaults):\n"
    "  ~server              host:port[,host:port]  (127.0.0.1:50051)\n"
    "  ~frame_id            the world frame, '/map' is 'map'  (map)\n"
    "  ~deadline            seconds per plan call  (10)\n"
    "  ~period              seconds between replans  (2)\n"
    "  ~replan_distance     metres travelled that trigger a replan  (1)\n"
    "  ~goal_tolerance      metres: the goal is reached  (0.3)\n"
    "  ~max_age             seconds: older odometry or map is not planned from  (5)\n"
    "  ~min_map_points      a smaller obstacle map is not planned from  (10)\n"
    "  ~diagnostics_period  seconds between /diagnostics  (1)\n"
    "  ~tf_timeout          seconds to wait for a transform of an input in another frame  (0.2)\n"
    "  ~frustum_range       metres of the drawn frusta  (1)\n"
    "  ~request             a PlanRequest as JSON for the fixed parts\n"
    "  ~robot ~aquanav_mode ~states ~time_budget ~objectives_ahead_only ~voxel_size\n"
    "  ~obstacles_are_scans ~ca_file ~cert_file ~key_file ~server_name\n"
    "Invalid parameters end the node with '~PARAM: reason' and exit status 2.\n\n"
    "Options (answered without a ROS master):\n"
    "  -h, --help   print this help and exit\n"
    "  --version    print the version and the libraries built with, and exit\n";

class BridgeNode {
 public:
  BridgeNode(ros::NodeHandle nh, ros::NodeHandle pnh, const BridgeOptions& options,
             client::Client* client, v1::PlanRequest base)
      : options_(options), clock_(options_), session_(client, std::move(base)) {
    plan_pub_ = pnh.advertise<nav_msgs::Path>("plan", 1, true);
    waypoints_pub_ = pnh.advertise<geometry_msgs::PoseArray>("waypoints", 1, true);
    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
    diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    subs_.push_back(nh.subscribe("odom", 1, &BridgeNode::OnOdometry, this));
    subs_.push_back(nh.subscribe("map/obstacles", 1, &BridgeNode::OnObstacles, this));
    subs_.push_back(nh.subscribe("map/features", 1, &BridgeNode::OnFeatures, this));
    subs_.push_back(nh.subscribe("goal", 1, &BridgeNode::OnGoal, this));
    subs_.push_back(nh.subscribe("map/free_space", 1, &BridgeNode::OnFreeSpace, this));
    timer_ = nh.createTimer(ros::Duration(kDefaultTick), &BridgeNode::OnTick, this);
    diagnostics_timer_ = nh.createTimer(ros::Duration(options_.diagnostics_period),
                                        &BridgeNode::OnDiagnostics, this);
  }

 private:
  std_msgs::Header Header() const {
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = options_.frame_id;
    return h;
  }

  // The inputs' status: logged and published when it changes, and at every diagnostics period
  // (OnDiagnostics) with the last plan's.
  void State(unsigned char level, const std::string& message) {
    if (message == input_message_ && level == input_level_) return;
    input_level_ = level;
    input_message_ = message;
    if (level == DiagnosticStatus::OK) {
      ROS_INFO("%s", message.c_str());
    } else {
      ROS_WARN("%s", message.c_str());
    }
    diagnostics_pub_.publish(StateMsg(level, message, Header()));
  }

  // A refused message: said at once, and it stays the input status (over any OK) until a later
  // message on the same topic is taken; planning goes on from the last one taken.
  void Refuse(const std::string& topic, const std::string& why) {
    refusals_[topic] = topic + ": refused, " + why;
    State(DiagnosticStatus::WARN, refusals_[topic]);
  }
  void Taken(const std::string& topic) { refusals_.erase(topic); }
  // The periodic input status: an OK gives way to a pending refusal.
  void Status(unsigned char level, const std::string& message) {
    if (level == DiagnosticStatus::OK && !refusals_.empty()) {
      return State(DiagnosticStatus::WARN, refusals_.begin()->second);
    }
    State(level, message);
  }

  void OnDiagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::DiagnosticArray a = StateMsg(input_level_, input_message_, Header());
    if (last_plan_) a.status.push_back(*last_plan_);
    diagnostics_pub_.publish(a);
  }

  // The transform from the message's frame into ~frame_id (identity when they are the same):
  // tf2's at the message's stamp (0: the latest), waiting at most ~tf_timeout. Without one the
  // input is refused, naming both frames and tf2's reason.
  std::optional<Eigen::Isometry3d> ToWorld(const std_msgs::Header& h, const std::string& topic) {
    if (SameFrame(h.frame_id, options_.frame_id)) return Eigen::Isometry3d::Identity();
    try {
      const geometry_msgs::TransformStamped t =
          tf_.lookupTransform(BareFrame(options_.frame_id), BareFrame(h.frame_id), h.stamp,
                              ros::Duration(options_.tf_timeout));
      return IsometryOf(t.transform);
    } catch (const tf2::TransformException& e) {
      Refuse(topic, "no transform from header.frame_id '" + h.frame_id + "' to ~frame_id '" +
                        options_.frame_id + "': " + e.what());
      return std::nullopt;
    }
  }

  // Why the inputs cannot be planned from now ("" when they can): stale odometry or map, or a
  // map too small to trust.
  std::string InputProblem() const {
    const double now = ros::Time::now().toSec();
    std::string why = Staleness("odom", now, odom_at_, options_.max_age);
    if (why.empty()) why = Staleness("map/obstacles", now, map_at_, options_.max_age);
    if (why.empty() && obstacles_->size() < std::size_t(options_.min_map_points)) {
      why = "map/obstacles: " + std::to_string(obstacles_->size()) +
            " points, fewer than ~min_map_points " + std::to_string(options_.min_map_points) +
            ": not planning from it (an empty map plans straight through what the sensor has "
            "not seen again)";
    }
    return why;
  }

  void OnOdometry(const nav_msgs::Odometry::ConstPtr& m) {
    const std::optional<Eigen::Isometry3d> world = ToWorld(m->header, "odom");
    if (!world) return;
    const auto& p = m->pose.pose;
    Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
    // ROS quaternions often come through float32 stages: within 1e-3 of unit they are
    // normalized here; farther off they are refused (the service rejects non-unit quaternions).
    if (!(std::abs(q.norm() - 1) <= 1e-3)) {
      Refuse("odom", "pose.pose.orientation is not a unit quaternion (norm " +
                         std::to_string(q.norm()) + ")");
      return;
    }
    const Eigen::Vector3d position(p.position.x, p.position.y, p.position.z);
    if (!position.allFinite()) {
      Refuse("odom", "pose.pose.position is not finite");
      return;
    }
    Taken("odom");
    position_ = *world * position;
    orientation_ = Eigen::Quaterniond(world->linear() * q.normalized().toRotationMatrix());
    odom_at_ = ros::Time::now().toSec();
  }

  bool ReadCloud(const sensor_msgs::PointCloud2& m, const std::string& topic,
                 std::optional<std::vector<Eigen::Vector3f>>* into, std::size_t* dropped) {
    const std::optional<Eigen::Isometry3d> world = ToWorld(m.header, topic);
    if (!world) return false;
    std::vector<Eigen::Vector3f> points;
    std::string why;
    if (!PointsFromCloud(m, &points, dropped, &why)) {
      Refuse(topic, why);
      return false;
    }
    TransformPoints(*world, &points);
    Taken(topic);
    *into = std::move(points);
    return true;
  }
  void OnObstacles(const sensor_msgs::PointCloud2::ConstPtr& m) {
    if (ReadCloud(*m, "map/obstacles", &obstacles_, &obstacles_dropped_)) {
      map_at_ = ros::Time::now().toSec();
    }
    // A scan from where the vehicle is now; before the first odometry, no origin to say.
    if (options_.obstacles_are_scans && obstacles_) scan_origin_ = position_;
  }
  void OnFreeSpace(const sensor_msgs::PointCloud2::ConstPtr& m) {
    ReadCloud(*m, "map/free_space", &free_space_, &free_dropped_);
  }

  // scene.observations for the next plan: the free points, and the obstacle map as one scan.
  v1::Observations Observations() const {
    v1::Observations o;
    if (free_space_ && !free_space_->empty()) {
      o.mutable_free_points()->set_xyz(v1::PackCloud(*free_space_));
    }
    if (scan_origin_ && obstacles_ && !obstacles_->empty()) {
      v1::SensorScan* s = o.add_scans();
      *s->mutable_origin() = v1::ToProto(*scan_origin_);
      s->set_first_point(0);
      s->set_point_count(obstacles_->size());
    }
    return o;
  }
  void OnFeatures(const sensor_msgs::PointCloud2::ConstPtr& m) {
    ReadCloud(*m, "map/features", &features_, &features_dropped_);
  }

  void OnGoal(const geometry_msgs::PoseStamped::ConstPtr& m) {
    const std::optional<Eigen::Isometry3d> world = ToWorld(m->header, "goal");
    if (!world) return;
    const Eigen::Vector3d g =
        *world * Eigen::Vector3d(m->pose.position.x, m->pose.position.y, m->pose.position.z);
    if (!g.allFinite()) {
      Refuse("goal", "pose.position is not finite");
      return;
    }
    Taken("goal");
    clock_.NewGoal(g);
  }

  void OnTick(const ros::TimerEvent&) {
    if (!position_) return Status(DiagnosticStatus::OK, "waiting for odometry on odom");
    if (!obstacles_) return Status(DiagnosticStatus::OK, "waiting for a map on map/obstacles");
    if (!clock_.has_goal()) return Status(DiagnosticStatus::OK, "waiting for a goal on goal");
    if (clock_.Reached(*position_)) return Status(DiagnosticStatus::OK, "goal reached");
    const std::string problem = InputProblem();
    if (!problem.empty()) return State(DiagnosticStatus::WARN, problem);
    Status(DiagnosticStatus::OK, "inputs current");
    const std::string trigger = clock_.Due(ros::Time::now().toSec(), *position_);
    if (!trigger.empty()) Replan(trigger);
  }

  void Replan(const std::string& trigger) {
    clock_.Planned(ros::Time::now().toSec(), *position_);
    const ros::Time stamp = ros::Time::now();
    v1::PlanResponse response;
    client::CallInfo info;
    session_.set_observations(Observations());
    const auto t0 = std::chrono::steady_clock::now();
    const grpc::Status st = session_.Plan(*position_, orientation_, clock_.goal(), *obstacles_,
                                          features_ ? &*features_ : nullptr, &response, &info);
    Report rep;
    rep.round_trip = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep.trigger = trigger;
    rep.code = v1::CodeName(st.error_code());
    rep.message = st.error_message();
    rep.obstacle_points = obstacles_->size();
    rep.feature_points = features_ ? features_->size() : obstacles_->size();
    rep.dropped_points = obstacles_dropped_ + (features_ ? features_dropped_ : 0);
    rep.server_version = info.server_version;
    const bool safe = st.ok() && response.trajectory_size() > 0;
    if (st.ok()) rep.response = &response;
    ++plans_;
    if (!safe) ++failures_;
    rep.plans = plans_;
    rep.failures = failures_;
    if (safe) Publish(response, stamp);
    const diagnostic_msgs::DiagnosticArray d = DiagnosticsMsg(rep, Header());
    last_plan_ = d.status.front();
    diagnostics_pub_.publish(d);
    const std::string what = st.ok() ? v1::PlanResponse::Outcome_Name(response.outcome()) +
                                           (safe ? "" : ": " + response.reason())
                                     : rep.code + ": " + rep.message;
    // A plan that failed is an ERROR, one that came back without a safe trajectory a WARN: the
    // follower keeps the last safe plan either way.
    if (!st.ok()) {
      ROS_ERROR("plan %d (%s): %s, %.3f s", plans_, trigger.c_str(), what.c_str(), rep.round_trip);
    } else if (!safe) {
      ROS_WARN("plan %d (%s): %s, %.3f s", plans_, trigger.c_str(), what.c_str(), rep.round_trip);
    } else {
      ROS_INFO("plan %d (%s): %s, %.3f s", plans_, trigger.c_str(), what.c_str(), rep.round_trip);
    }
  }

  void Publish(const v1::PlanResponse& r, const ros::Time& stamp) {
    std_msgs::Header h = Header();
    h.stamp = stamp;
    plan_pub_.publish(PathMsg(r, h));
    waypoints_pub_.publish(WaypointsMsg(r, h));
    markers_pub_.publish(MarkersMsg(r, h, options_.frustum_range));
  }

  const BridgeOptions options_;
  ReplanClock clock_;
  client::ReplanningSession session_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_{tf_};  // its own thread fills tf_ while callbacks wait
  ros::Publisher plan_pub_, waypoints_pub_, markers_pub_, diagnostics_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_, diagnostics_timer_;
  std::optional<Eigen::Vector3d> position_;
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  std::optional<std::vector<Eigen::Vector3f>> obstacles_, features_, free_space_;
  std::optional<Eigen::Vector3d> scan_origin_;
  std::size_t obstacles_dropped_ = 0, features_dropped_ = 0, free_dropped_ = 0;
  std::map<std::string, std::string> refusals_;  // topic -> its last refusal, until one is taken
  double odom_at_ = 0, map_at_ = 0;              // ROS seconds of the last accepted message of each
  int plans_ = 0, failures_ = 0;
  unsigned char input_level_ = DiagnosticStatus::OK;
  std::string input_message_ = "starting";
  std::optional<DiagnosticStatus> last_plan_;
};

// A parameter that is set must have the right type: a wrong one is an error, never a default.
template <typename T>
bool Param(const ros::NodeHandle& pnh, const std::string& name, const char* type, T* out,
           std::string* error) {
  if (!pnh.hasParam(name)) return true;
  if (!pnh.getParam(name, *out)) {
    *error = "~" + name + ": must be " + type;
    return false;
  }
  return true;
}

template <typename T>
bool Optional(const ros::NodeHandle& pnh, const std::string& name, const char* type,
              std::optional<T>* out, std::string* error) {
  if (!pnh.hasParam(name)) return true;
  T v{};
  if (!Param(pnh, name, type, &v, error)) return false;
  *out = v;
  return true;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  for (std::string p; std::getline(ss, p, ',');) {
    const std::size_t a = p.find_first_not_of(" \t"), b = p.find_last_not_of(" \t");
    parts.push_back(a == std::string::npos ? "" : p.substr(a, b - a + 1));  // "a:1, b:2"
  }
  return parts;
}

bool ReadOptions(const ros::NodeHandle& pnh, BridgeOptions* o, std::string* error) {
  std::string servers;
  const bool ok =
      Param(pnh, "server", "a string", &servers, error) &&
      Param(pnh, "ca_file", "a string", &o->ca_file, error) &&
      Param(pnh, "cert_file", "a string", &o->cert_file, error) &&
      Param(pnh, "key_file", "a string", &o->key_file, error) &&
      Param(pnh, "server_name", "a string", &o->server_name, error) &&
      Param(pnh, "deadline", "a number", &o->deadline, error) &&
      Param(pnh, "frame_id", "a string", &o->frame_id, error) &&
      Param(pnh, "period", "a number", &o->period, error) &&
      Param(pnh, "replan_distance", "a number", &o->replan_distance, error) &&
      Param(pnh, "goal_tolerance", "a number", &o->goal_tolerance, error) &&
      Param(pnh, "frustum_range", "a number", &o->frustum_range, error) &&
      Param(pnh, "max_age", "a number", &o->max_age, error) &&
      Param(pnh, "min_map_points", "an integer", &o->min_map_points, error) &&
      Param(pnh, "diagnostics_period", "a number", &o->diagnostics_period, error) &&
      Param(pnh, "tf_timeout", "a number", &o->tf_timeout, error) &&
      Param(pnh, "request", "a string", &o->request_file, error) &&
      Optional(pnh, "robot", "a string", &o->robot, error) &&
      Optional(pnh, "aquanav_mode", "a bool", &o->aquanav_mode, error) &&
      Optional(pnh, "states", "an integer", &o->states, error) &&
      Optional(pnh, "time_budget", "a number", &o->time_budget, error) &&
      Optional(pnh, "objectives_ahead_only", "a bool", &o->objectives_ahead_only, error) &&
      Optional(pnh, "voxel_size", "a number", &o->voxel_size, error) &&
      Param(pnh, "obstacles_are_scans", "a bool", &o->obstacles_are_scans, error);
  if (!ok) return false;
  if (pnh.hasParam("server")) o->servers = Split(servers);
  *error = o->Validate();
  return error->empty();
}

// The fixed part of every request: ~request's file, then the parameters that are set.
bool BaseRequest(const BridgeOptions& o, v1::PlanRequest* base, std::string* error) {
  if (!o.request_file.empty()) {
    std::ifstream in(o.request_file);
    std::stringstream ss;
    ss << in.rdbuf();
    if (!in) return *error = "~request: cannot read " + o.request_file, false;
    const auto st = google::protobuf::util::JsonStringToMessage(ss.str(), base);
    if (!st.ok()) {
      return *error = "~request: " + o.request_file + " is not a PlanRequest: " + st.ToString(),
             false;
    }
  }
  if (o.robot) base->mutable_robot()->set_preset(*o.robot);
  v1::PlanOptions* opt = base->mutable_options();
  if (o.aquanav_mode) opt->set_aquanav_mode(*o.aquanav_mode);
  if (o.states) opt->set_states(*o.states);
  if (o.time_budget) opt->set_time_budget(*o.time_budget);
  if (o.objectives_ahead_only) opt->set_objectives_ahead_only(*o.objectives_ahead_only);
  if (o.voxel_size) base->mutable_scene()->set_voxel_size(*o.voxel_size);
  return true;
}

std::unique_ptr<client::Client> Connect(const BridgeOptions& o, std::string* error) {
  client::ClientOptions c;
  c.servers = o.servers;
  c.deadline = o.deadline;
  c.ca_file = o.ca_file;
  c.cert_file = o.cert_file;
  c.key_file = o.key_file;
  c.server_name = o.server_name;
  grpc::Status st;
  auto client = client::Client::Create(c, &st);
  if (!client) *error = st.error_message();
  return client;
}

}  // namespace
}  // namespace aquavis::ros_bridge

int main(int argc, char** argv) {
  using namespace aquavis::ros_bridge;
  // Answered before ros::init, which would wait for a master.
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--version") {
      std::fputs(aquavis::program::VersionText("aquavis_ros_bridge").c_str(), stdout);
      return 0;
    }
  }
  // Line by line under roslaunch too (stdout is a pipe there): the log shows each plan as it ends.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "aquavis_ros_bridge");
  ros::NodeHandle nh, pnh("~");
  BridgeOptions options;
  aquavis::v1::PlanRequest base;
  std::string error;
  std::unique_ptr<aquavis::client::Client> client;
  if (!ReadOptions(pnh, &options, &error) || !BaseRequest(options, &base, &error) ||
      !(client = Connect(options, &error))) {
    ROS_FATAL("%s", error.c_str());
    return 2;
  }
  BridgeNode node(nh, pnh, options, client.get(), std::move(base));
  ROS_INFO("aquavis_ros_bridge: planning with %s in frame '%s'", options.servers.front().c_str(),
           options.frame_id.c_str());
  ros::spin();
  return 0;
}
