#include "aquavis/sim/closed_loop.h"

#include <chrono>
#include <cmath>

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <fstream>
#include <limits>

#include "aquavis/client/replanning_session.h"
#include "aquavis/convert/convert.h"
#include "aquavis/sim/feature_map.h"
#include "aquavis/v1/eigen_conversions.h"
#include "aquavis/v1/status_names.h"

namespace aquavis::sim {

std::vector<Waypoint> SpaceWaypoints(const std::vector<Waypoint>& in, double spacing) {
  std::vector<Waypoint> out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const bool last = i + 1 == in.size();
    if (out.empty() || last || (in[i].position - out.back().position).norm() >= spacing) {
      // A last waypoint too close to the previous kept one replaces it (the goal matters).
      if (last && !out.empty() && (in[i].position - out.back().position).norm() < spacing &&
          out.size() > 1) {
        out.back() = in[i];
      } else {
        out.push_back(in[i]);
      }
    }
  }
  return out;
}

namespace {

// The follower's predicted path for `waypoints`, scored by the server at d_safe itself: its
// minimum segment clearance (-infinity when the call fails: refused, never followed blind).
double PredictedClearance(client::Client* client, const v1::PlanRequest& base,
                          const ClosedLoopOptions& options, const Vehicle& vehicle,
                          const std::vector<Waypoint>& waypoints) {
  // Long enough for the whole plan at cruise speed, with room for turns.
  double length = 0;
  Eigen::Vector3d at = vehicle.pose().position;
  for (const Waypoint& w : waypoints) {
    length += (w.position - at).norm();
    at = w.position;
  }
  const double horizon = 3.0 * length / options.vehicle.speed + 30.0;
  const std::vector<Pose> path =
      PredictPath(vehicle, waypoints, options.dt, options.prediction_step, horizon);
  v1::EvaluateTrajectoryRequest eval;
  *eval.mutable_robot() = base.robot();
  eval.mutable_robot()->set_clearance(options.clearance);
  *eval.mutable_scene() = base.scene();
  eval.mutable_scene()->clear_feature_cloud();
  for (const Pose& p : path) *eval.add_trajectory() = v1::ToProto(p.position, p.orientation);
  if (eval.trajectory_size() < 2) *eval.add_trajectory() = eval.trajectory(0);
  eval.set_check_occlusion(false);
  v1::EvaluateTrajectoryResponse er;
  if (!client->EvaluateTrajectory(eval, &er).ok()) return -std::numeric_limits<double>::infinity();
  return er.metrics().min_segment_clearance();
}

}  // namespace

v1::PlanRequest BaseRequest(const SimWorld& world, const ClosedLoopOptions& options) {
  v1::PlanRequest r = convert::ToPlanRequest(world.plan);
  r.mutable_robot()->set_preset("aqua2");
  r.mutable_robot()->set_clearance(options.clearance + options.tracking_margin);
  v1::ExtractionOptions* e = r.mutable_extraction();
  e->set_eps(0.2);
  e->set_min_points(5);
  e->set_memory_capacity(15);
  e->set_merge_radius(0.5);
  r.mutable_options()->set_aquanav_mode(options.aquanav);
  r.mutable_options()->set_objectives_ahead_only(options.objectives_ahead_only);
  r.mutable_weights()->set_v_w(options.v_w);
  return r;
}

namespace {

// The request of one replan, as JSON, into options.dump_dir (plan_NNN.json): what the server saw.
void DumpRequest(const v1::PlanRequest& base, const client::ReplanningSession& session,
                 const Pose& pose, const Eigen::Vector3d& goal,
                 const std::vector<Eigen::Vector3f>& obstacles,
                 const std::vector<Eigen::Vector3f>& features, const std::string& dir,
                 std::size_t index) {
  v1::PlanRequest req = base;
  *req.mutable_start() = v1::ToProto(pose.position, pose.orientation);
  *req.mutable_goal() = v1::ToProto(goal);
  req.mutable_scene()->mutable_obstacle_cloud()->set_xyz(v1::PackCloud(obstacles));
  req.mutable_scene()->mutable_feature_cloud()->set_xyz(v1::PackCloud(features));
  *req.mutable_memory() = session.memory();
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(req, &json);
  char name[32];
  std::snprintf(name, sizeof name, "/plan_%03zu.json", index);
  std::ofstream(dir + name) << json;
}

// Hands a plan the server reported safe to the vehicle, unless its predicted tracking fails
// (options.check_tracking). Fills rec's predicted clearance and its followed/refused flags.
void FollowIfSafe(client::Client* client, const v1::PlanRequest& base,
                  const ClosedLoopOptions& options, const client::Plan& plan,
                  const v1::PlanResponse& response, Vehicle* vehicle, ReplanRecord* rec) {
  // Only a plan the evaluator passed is followed (nothing unsafe is ever executed).
  if (!plan.safe || !response.metrics().collision_free() || plan.waypoints.size() < 2) return;
  std::vector<Waypoint> wps;
  for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
    wps.push_back({plan.waypoints[i].position, plan.waypoints[i].roll});
  }
  const std::vector<Waypoint> spaced = SpaceWaypoints(wps, options.waypoint_spacing);
  rec->predicted_clearance = std::numeric_limits<double>::infinity();
  if (options.check_tracking) {
    rec->predicted_clearance = PredictedClearance(client, base, options, *vehicle, spaced);
    rec->refused_tracking = !(rec->predicted_clearance >= options.clearance);
  }
  if (rec->refused_tracking) return;
  vehicle->Follow(spaced);
  rec->followed = true;
}

// One replan from the vehicle's pose at time t with the map's features; the vehicle follows the
// answer when it is safe.
ReplanRecord Replan(client::Client* client, client::ReplanningSession* session,
                    const v1::PlanRequest& base, const ClosedLoopOptions& options, double t,
                    const Eigen::Vector3d& goal, const std::vector<Eigen::Vector3f>& obstacles,
                    const std::vector<Eigen::Vector3f>& features, Vehicle* vehicle) {
  const Pose pose = vehicle->pose();
  v1::PlanResponse response;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status st =
      session->Plan(pose.position, pose.orientation, goal, obstacles, &features, &response);
  ReplanRecord rec;
  rec.time = t;
  rec.start = pose;
  rec.round_trip = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.code = v1::CodeName(st.error_code());
  rec.map_points = int(features.size());
  if (!st.ok()) return rec;
  const client::Plan plan = client::Client::Decode(response);
  rec.outcome = plan.outcome;
  rec.server_total = response.timings().total();
  rec.plan_m = response.metrics().m();
  rec.plan_clearance = response.metrics().min_segment_clearance();
  rec.objectives = response.objectives_size();
  for (const auto& w : plan.waypoints) rec.waypoints.push_back({w.position, w.roll});
  FollowIfSafe(client, base, options, plan, response, vehicle, &rec);
  return rec;
}

// The driven path (one state per scan), scored by the server against the ground-truth feature
// centres at d_safe itself, into result->driven. Returns the error, empty when the call worked.
std::string ScoreDrivenPath(client::Client* client, const v1::PlanRequest& base,
                            const ClosedLoopOptions& options, const SimWorld& world,
                            ClosedLoopResult* result) {
  v1::EvaluateTrajectoryRequest eval;
  *eval.mutable_robot() = base.robot();
  eval.mutable_robot()->set_clearance(options.clearance);
  *eval.mutable_scene() = base.scene();
  eval.mutable_scene()->clear_feature_cloud();
  for (const ClosedLoopSample& s : result->samples) {
    *eval.add_trajectory() = v1::ToProto(s.pose.position, s.pose.orientation);
  }
  for (const Eigen::Vector3d& c : world.feature_centres) *eval.add_objectives() = v1::ToProto(c);
  if (eval.trajectory_size() < 2) {
    const v1::Pose only = eval.trajectory(0);
    *eval.add_trajectory() = only;
  }
  v1::EvaluateTrajectoryResponse er;
  const grpc::Status st = client->EvaluateTrajectory(eval, &er);
  if (!st.ok()) {
    return std::string("EvaluateTrajectory: ") + v1::CodeName(st.error_code()) + ": " +
           st.error_message();
  }
  result->driven = er.metrics();
  return "";
}

}  // namespace

ClosedLoopResult RunClosedLoop(client::Client* client, const SimWorld& world,
                               const ClosedLoopOptions& options) {
  ClosedLoopResult result;
  const v1::PlanRequest base = BaseRequest(world, options);
  std::vector<Eigen::Vector3f> floor_cloud(world.plan.scene.obstacle_cloud.begin(),
                                           world.plan.scene.obstacle_cloud.end());
  client::ReplanningSession session(client, base);
  const Lidar lidar(options.lidar);
  Vehicle vehicle(world.plan.start, options.vehicle);
  FeatureMap map(options.map_voxel, options.max_map_points);
  const Eigen::Vector3d goal = world.plan.goal;

  const int steps_per_scan = std::max(1, int(std::lround(options.scan_period / options.dt)));
  const int steps_per_plan = std::max(1, int(std::lround(options.replan_period / options.dt)));
  const int max_steps = int(std::ceil(options.timeout / options.dt));
  bool have_plan = false;
  int seeing = 0;
  for (int step = 0;; ++step) {
    const double t = step * options.dt;
    const Pose& pose = vehicle.pose();
    const double to_goal = (pose.position - goal).norm();
    const bool reached = to_goal < options.goal_radius;
    if (step % steps_per_scan == 0 || reached) {
      const PointCloud scan = lidar.Scan(world.sim, pose);
      map.Add(scan);
      result.samples.push_back({t, pose, int(scan.size())});
      if (int(scan.size()) >= options.min_features) ++seeing;
    }
    if (reached || step >= max_steps) {
      result.reached = reached;
      result.time = t;
      break;
    }
    const bool due = step % steps_per_plan == 0 || (!have_plan && vehicle.done());
    if (due && to_goal > options.final_approach) {
      const std::vector<Eigen::Vector3f> features = map.Points();
      if (!options.dump_dir.empty()) {
        DumpRequest(base, session, pose, goal, floor_cloud, features, options.dump_dir,
                    result.replans.size());
      }
      const ReplanRecord rec =
          Replan(client, &session, base, options, t, goal, floor_cloud, features, &vehicle);
      have_plan = have_plan || rec.followed;
      if (rec.refused_tracking) ++result.refused_tracking;
      if (!rec.followed) ++result.failed_replans;
      result.replans.push_back(rec);
    }
    vehicle.Step(options.dt);
  }
  result.travelled = vehicle.travelled();
  result.feature_m = result.samples.empty() ? 0.0 : double(seeing) / result.samples.size();
  result.memory = session.memory();
  result.error = ScoreDrivenPath(client, base, options, world, &result);
  return result;
}

std::vector<Pose> PredictPath(const Vehicle& vehicle, const std::vector<Waypoint>& waypoints,
                              double dt, double step, double horizon) {
  Vehicle v = vehicle;
  v.Follow(waypoints);
  const int every = std::max(1, int(std::lround(step / dt)));
  const int steps = int(std::ceil(horizon / dt));
  std::vector<Pose> path = {v.pose()};
  for (int i = 1; i <= steps && !v.done(); ++i) {
    v.Step(dt);
    if (i % every == 0 || v.done()) path.push_back(v.pose());
  }
  return path;
}

}  // namespace aquavis::sim
