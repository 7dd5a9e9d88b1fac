// aquavis_ros_bridge: conversions between ROS 1 messages and the service's messages, kept apart
// from the node so that each is tested alone (tests/client/ros_bridge_test.cc).
//
// What the bridge publishes, all in the world frame `frame_id` (see bridge_options.h):
//   ~plan       nav_msgs/Path: every state of the trajectory, the pose as planned; each pose's
//               stamp is the plan's stamp plus the state's time at the robot's speed.
//   ~waypoints  geometry_msgs/PoseArray: the follower's waypoints (PlanResponse.waypoints). The
//               position is the waypoint's; the orientation is Z-Y-X Euler with pitch 0, yaw the
//               horizontal heading to the next waypoint (the last: the final leg's; a vertical
//               leg keeps the heading before it) and roll the waypoint's roll, so
//               RollOf(orientation) gives the follower its roll back at any heading, vertical
//               legs included.
//   ~markers    visualization_msgs/MarkerArray for RViz: "objectives" (gold spheres, as planned
//               against), "trajectory" (a line strip), "bodies" (each state's body box) and
//               "frusta" (each state's camera pyramids to frustum_range metres), both green where
//               the state sees an objective and red where it sees none. A DELETEALL comes first,
//               so a shorter plan leaves no stale markers behind.
//   /diagnostics  diagnostic_msgs/DiagnosticArray: one status per plan attempt (see Report).
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "aquavis/v1/planner_service.pb.h"

namespace aquavis::ros_bridge {

/// The x, y, z fields of a PointCloud2 (FLOAT32 or FLOAT64, little-endian, any point_step,
/// organized or not) as world points. Points with a non-finite coordinate are ROS's "no return"
/// and are left out, counted in `dropped`. False with `why` ("<field>: <reason>") when the
/// message cannot be read: a missing or non-float x/y/z field, big-endian data, a data size that
/// does not match width x height x point_step.
bool PointsFromCloud(const sensor_msgs::PointCloud2& cloud, std::vector<Eigen::Vector3f>* points,
                     std::size_t* dropped, std::string* why);

geometry_msgs::Pose PoseMsg(const Eigen::Vector3d& position, const Eigen::Quaterniond& q);

/// A tf transform (translation, rotation quaternion normalized) as an isometry: the pose of the
/// child frame in the parent frame, mapping child coordinates to parent coordinates.
Eigen::Isometry3d IsometryOf(const geometry_msgs::Transform& t);
/// Every point p replaced by t * p (in double, stored back as float).
void TransformPoints(const Eigen::Isometry3d& t, std::vector<Eigen::Vector3f>* points);

/// Z-Y-X Euler roll of a quaternion (radians).
double RollOf(const geometry_msgs::Quaternion& q);

nav_msgs::Path PathMsg(const v1::PlanResponse& response, const std_msgs::Header& header);
geometry_msgs::PoseArray WaypointsMsg(const v1::PlanResponse& response,
                                      const std_msgs::Header& header);
visualization_msgs::MarkerArray MarkersMsg(const v1::PlanResponse& response,
                                           const std_msgs::Header& header, double frustum_range);

/// What one plan attempt came to, for the diagnostics message.
struct Report {
  std::string trigger;                         ///< "new goal", "period", "progress"
  std::string code;                            ///< gRPC code name: "OK", "UNAVAILABLE", ...
  std::string message;                         ///< the error's message ("" on OK)
  const v1::PlanResponse* response = nullptr;  ///< set on OK
  double round_trip = 0;                       ///< seconds, the call as the bridge saw it
  std::size_t obstacle_points = 0, feature_points = 0, dropped_points = 0;
  int plans = 0, failures = 0;  ///< attempts so far, and those without a safe plan
  std::string server_version;
};

/// One DiagnosticStatus named "aquavis_ros_bridge: plan": level OK for CONVERGED*, WARN for the
/// *_SAFE outcomes and for NO_SAFE_TRAJECTORY (nothing published; the follower keeps the last
/// plan), ERROR for a call that failed (message "CODE: message"); key-values outcome, m,
/// min_clearance, path_length, round_trip, states, objectives, obstacle_points, feature_points,
/// dropped_points, plans, failures, trigger, server_version; and unknown_overall, unknown_worst,
/// unknown_worst_segment when the response measured unknown space (PlanResponse.unknown).
/// Named kPlanStatusName.
diagnostic_msgs::DiagnosticArray DiagnosticsMsg(const Report& report,
                                                const std_msgs::Header& header);

/// The two statuses the bridge publishes on /diagnostics: the last plan's (DiagnosticsMsg) and
/// the inputs' (StateMsg), each under its own name so that a monitor keeps both.
inline constexpr char kPlanStatusName[] = "aquavis_ros_bridge: plan";
inline constexpr char kInputStatusName[] = "aquavis_ros_bridge: input";

/// One status: `level`, `name`, `message`, hardware_id "aquavis".
diagnostic_msgs::DiagnosticStatus Status(unsigned char level, const std::string& name,
                                         const std::string& message);

/// The inputs' status ("waiting for odometry", "goal reached", a refused or stale message, a
/// too-small map): level OK or WARN, named kInputStatusName.
diagnostic_msgs::DiagnosticArray StateMsg(unsigned char level, const std::string& message,
                                          const std_msgs::Header& header);

}  // namespace aquavis::ros_bridge
