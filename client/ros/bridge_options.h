// aquavis_ros_bridge: what the node reads from the ROS parameter server (its private namespace,
// ~name), with the documented defaults as named constants, validated once in Validate(); and
// ReplanClock, the node's decision of when to replan.
//
// Frames: the bridge plans and publishes in one world frame, `frame_id` (default "map";
// right-handed, z up, as the service's world frame); frame names compare without a leading '/'
// ("/map" is "map", as tf2 has it). An input stamped in another frame (odometry, clouds, goal)
// is brought into frame_id through tf2 at its header.stamp (stamp 0: the latest transform),
// waiting at most `tf_timeout` seconds; with no transform it is refused, naming both frames and
// tf2's reason (a WARN on the input status). A refused message of any kind stays the input
// status until a later message on the same topic is taken; planning goes on from the last one
// taken.
//
// Inputs it will not plan from (each a WARN on the "aquavis_ros_bridge: input" status): odometry
// or an obstacle map whose last message arrived more than `max_age` seconds ago (its publisher
// stopped: the pose or the map is no longer the vehicle's), and an obstacle map of fewer than
// `min_map_points` points (an empty map would plan straight through everything the sensor has
// not yet seen again).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace aquavis::ros_bridge {

inline constexpr char kDefaultServer[] = "127.0.0.1:50051";
inline constexpr char kDefaultFrame[] = "map";
inline constexpr double kDefaultDeadline = 10.0;          ///< seconds per Plan call
inline constexpr double kDefaultPeriod = 2.0;             ///< seconds between replans
inline constexpr double kDefaultReplanDistance = 1.0;     ///< metres travelled that trigger one
inline constexpr double kDefaultGoalTolerance = 0.3;      ///< metres: the goal counts as reached
inline constexpr double kDefaultFrustumRange = 1.0;       ///< metres: drawn frustum depth (RViz)
inline constexpr double kDefaultTick = 0.1;               ///< seconds between trigger checks
inline constexpr double kDefaultMaxAge = 5.0;             ///< seconds: older inputs are stale
inline constexpr int kDefaultMinMapPoints = 10;           ///< fewer: the map is not planned from
inline constexpr double kDefaultDiagnosticsPeriod = 1.0;  ///< seconds between /diagnostics
inline constexpr double kDefaultTfTimeout = 0.2;          ///< seconds to wait for a transform

struct BridgeOptions {
  std::vector<std::string> servers = {kDefaultServer};    ///< ~server: "host:port[,host:port]"
  std::string ca_file, cert_file, key_file, server_name;  ///< ~ca_file ...: TLS as the CLI's
  double deadline = kDefaultDeadline;                     ///< ~deadline, > 0
  std::string frame_id = kDefaultFrame;                   ///< ~frame_id, non-empty
  double period = kDefaultPeriod;                         ///< ~period, > 0
  double replan_distance = kDefaultReplanDistance;        ///< ~replan_distance, > 0
  double goal_tolerance = kDefaultGoalTolerance;          ///< ~goal_tolerance, >= 0
  double frustum_range = kDefaultFrustumRange;            ///< ~frustum_range, > 0
  double max_age = kDefaultMaxAge;                        ///< ~max_age, seconds, > 0
  int min_map_points = kDefaultMinMapPoints;              ///< ~min_map_points, >= 0
  double diagnostics_period = kDefaultDiagnosticsPeriod;  ///< ~diagnostics_period, s, > 0
  double tf_timeout = kDefaultTfTimeout;                  ///< ~tf_timeout, seconds, >= 0
  /// ~request: a PlanRequest in protobuf JSON for the fixed parts (robot, weights, extraction,
  /// options, scene primitives); "" none. The parameters below, when set, override it.
  std::string request_file;
  std::optional<std::string> robot;           ///< ~robot: a preset name (absent: aqua2)
  std::optional<bool> aquanav_mode;           ///< ~aquanav_mode
  std::optional<int> states;                  ///< ~states (the server checks the range)
  std::optional<double> time_budget;          ///< ~time_budget, seconds
  std::optional<bool> objectives_ahead_only;  ///< ~objectives_ahead_only
  std::optional<double> voxel_size;           ///< ~voxel_size, metres
  /// ~obstacles_are_scans: each map/obstacles message is one sensor scan taken at the odometry
  /// position of its arrival (a sonar sweep, a stereo frame), sent as scene.observations.scans;
  /// false (default): the obstacle map is accumulated, and only map/free_space says where the
  /// sensor looked.
  bool obstacles_are_scans = false;

  /// "" when valid, else "~<param>: <reason>" for the first invalid parameter.
  std::string Validate() const;
};

/// The frame's name as tf2 has it: without a leading '/'.
std::string BareFrame(const std::string& frame);
/// `a` and `b` name the same frame: equal once a leading '/' is dropped from each.
bool SameFrame(const std::string& a, const std::string& b);

/// Why an input that last arrived at `arrived` (seconds) is stale at `now` ("" when it is not):
/// "<topic>: stale, its last message arrived 7.2 s ago (~max_age 5 s)".
std::string Staleness(const std::string& topic, double now, double arrived, double max_age);

/// When to replan: at a new goal, when `period` seconds have passed since the last plan, or when
/// the vehicle has moved `replan_distance` metres from where the last plan started. Never while
/// the goal is reached (within goal_tolerance). Times are ROS times in seconds.
class ReplanClock {
 public:
  explicit ReplanClock(const BridgeOptions& options) : options_(options) {}

  void NewGoal(const Eigen::Vector3d& goal);
  /// Why a replan is due now ("new goal", "period", "progress"), or "" when none is.
  std::string Due(double now, const Eigen::Vector3d& position) const;
  /// A plan was asked for at `now` from `position` (whatever its outcome).
  void Planned(double now, const Eigen::Vector3d& position);
  bool Reached(const Eigen::Vector3d& position) const;
  bool has_goal() const { return goal_.has_value(); }
  const Eigen::Vector3d& goal() const { return *goal_; }

 private:
  const BridgeOptions& options_;
  std::optional<Eigen::Vector3d> goal_;
  bool goal_new_ = false;
  std::optional<double> last_time_;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
};

}  // namespace aquavis::ros_bridge
