// The ROS 1 bridge (client/ros). Units: the message conversions, the options' validation and the
// replanning clock, each alone. RosLoopback: the node itself, started by
// tests/client/ros_bridge_test.sh with roslaunch (a roscore on loopback, the installed launch
// file) against a real server: this test replays odometry, a map and goals, and checks what the
// node publishes against a direct call to the same server with the same request.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <nav_msgs/Odometry.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>

#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "aquavis/client/client.h"
#include "aquavis/v1/eigen_conversions.h"
#include "bridge_options.h"
#include "ros_messages.h"

namespace aquavis::ros_bridge {
namespace {

sensor_msgs::PointCloud2 Cloud(const std::vector<Eigen::Vector3f>& pts, std::uint8_t type = 7,
                               std::uint32_t pad = 4) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = "map";
  c.height = 1;
  c.width = static_cast<std::uint32_t>(pts.size());
  const std::uint32_t size = type == 7 ? 4 : 8;
  const char* names[3] = {"x", "y", "z"};
  for (std::uint32_t k = 0; k < 3; ++k) {
    sensor_msgs::PointField f;
    f.name = names[k];
    f.offset = k * size;
    f.datatype = type;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.point_step = 3 * size + pad;  // padding, as an intensity field would leave
  c.row_step = c.point_step * c.width;
  c.data.assign(c.row_step, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      std::uint8_t* p = c.data.data() + i * c.point_step + k * size;
      if (type == 7) {
        const float v = pts[i][k];
        std::memcpy(p, &v, 4);
      } else {
        const double v = pts[i][k];
        std::memcpy(p, &v, 8);
      }
    }
  }
  return c;
}

TEST(RosMessagesTest, CloudsOfEitherFloatTypeAreReadAndNoReturnsAreCounted) {
  const float nan = std::nanf("");
  const std::vector<Eigen::Vector3f> pts = {{1, 2, 3}, {nan, 0, 0}, {-4.5F, 0.25F, 7}};
  for (std::uint8_t type : {std::uint8_t{7}, std::uint8_t{8}}) {
    std::vector<Eigen::Vector3f> out;
    std::size_t dropped = 9;
    std::string why;
    ASSERT_TRUE(PointsFromCloud(Cloud(pts, type), &out, &dropped, &why)) << why;
    ASSERT_EQ(out.size(), 2U);
    EXPECT_EQ(dropped, 1U);
    EXPECT_EQ(out[0], pts[0]);
    EXPECT_EQ(out[1], pts[2]);
  }
}

TEST(RosMessagesTest, UnreadableCloudsAreRefusedNamingTheField) {
  std::vector<Eigen::Vector3f> out;
  std::size_t dropped = 0;
  std::string why;
  sensor_msgs::PointCloud2 c = Cloud({{1, 2, 3}});
  c.fields[2].name = "intensity";
  EXPECT_FALSE(PointsFromCloud(c, &out, &dropped, &why));
  EXPECT_EQ(why, "fields: no 'z' field");
  c = Cloud({{1, 2, 3}});
  c.fields[1].datatype = 2;  // UINT8
  EXPECT_FALSE(PointsFromCloud(c, &out, &dropped, &why));
  EXPECT_EQ(why.rfind("fields.y: must be FLOAT32 or FLOAT64", 0), 0U) << why;
  c = Cloud({{1, 2, 3}, {4, 5, 6}});
  c.data.resize(c.data.size() - 1);
  EXPECT_FALSE(PointsFromCloud(c, &out, &dropped, &why));
  EXPECT_EQ(why.rfind("data: ", 0), 0U) << why;
  c = Cloud({{1, 2, 3}});
  c.is_bigendian = true;
  EXPECT_FALSE(PointsFromCloud(c, &out, &dropped, &why));
  EXPECT_EQ(why.rfind("is_bigendian", 0), 0U) << why;
  c = Cloud({{1, 2, 3}});
  c.fields[2].offset = c.point_step - 2;
  EXPECT_FALSE(PointsFromCloud(c, &out, &dropped, &why));
  EXPECT_EQ(why.rfind("fields.z: offset", 0), 0U) << why;
}

v1::PlanResponse TwoStateResponse() {
  v1::PlanResponse r;
  r.set_outcome(v1::PlanResponse::CONVERGED);
  const Eigen::Vector3d p[3] = {{0, 0, 1}, {1, 1, 1}, {1, 1, 2}};
  const double roll[3] = {0.3, -1.2, 2.5};
  for (int i = 0; i < 3; ++i) {
    v1::Waypoint* w = r.add_waypoints();
    *w->mutable_position() = v1::ToProto(p[i]);
    w->set_roll(roll[i]);
    v1::TimedPose* t = r.add_trajectory();
    *t->mutable_pose() =
        v1::ToProto(p[i], Eigen::Quaterniond(Eigen::AngleAxisd(roll[i], Eigen::Vector3d::UnitX())));
    t->set_time(2.0 * i);
    r.mutable_metrics()->add_states()->add_visible_objectives(i == 1 ? 0 : 0);
  }
  r.mutable_metrics()->mutable_states(2)->clear_visible_objectives();  // state 2 sees nothing
  *r.add_objectives() = v1::ToProto(Eigen::Vector3d(2, 0, 0));
  *r.mutable_robot()->mutable_body_size() = v1::ToProto(Eigen::Vector3d(0.65, 0.45, 0.13));
  v1::Camera* c = r.mutable_robot()->add_cameras();
  c->set_hfov(2.0);
  c->set_vfov(1.5);
  c->set_max_range(6);
  return r;
}

TEST(RosMessagesTest, WaypointsKeepTheirRollAndPointAtTheNextWaypoint) {
  const v1::PlanResponse r = TwoStateResponse();
  std_msgs::Header h;
  h.frame_id = "map";
  const geometry_msgs::PoseArray a = WaypointsMsg(r, h);
  ASSERT_EQ(a.poses.size(), 3U);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(RollOf(a.poses[i].orientation), r.waypoints(i).roll(), 1e-12) << i;
    EXPECT_DOUBLE_EQ(a.poses[i].position.x, r.waypoints(i).position().x());
  }
  const auto forward = [&](int i) {
    const auto& q = a.poses[i].orientation;
    return Eigen::Quaterniond(q.w, q.x, q.y, q.z) * Eigen::Vector3d::UnitX();
  };
  EXPECT_NEAR((forward(0) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0, 1e-12);
  // The leg from 1 to 2 is vertical: the heading before it is kept, pitch stays 0.
  EXPECT_NEAR((forward(1) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0, 1e-12);
  EXPECT_NEAR((forward(2) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0, 1e-12);
}

TEST(RosMessagesTest, ThePathIsTimedAndTheMarkersAreColouredByVisibility) {
  const v1::PlanResponse r = TwoStateResponse();
  std_msgs::Header h;
  h.frame_id = "map";
  h.stamp = ros::Time(100.0);
  const nav_msgs::Path path = PathMsg(r, h);
  ASSERT_EQ(path.poses.size(), 3U);
  EXPECT_DOUBLE_EQ(path.poses[2].header.stamp.toSec(), 104.0);
  EXPECT_NEAR(RollOf(path.poses[1].pose.orientation), -1.2, 1e-12);
  const visualization_msgs::MarkerArray m = MarkersMsg(r, h, 1.0);
  ASSERT_FALSE(m.markers.empty());
  EXPECT_EQ(m.markers[0].action, 3);  // DELETEALL first
  int bodies = 0, frusta = 0, objectives = 0;
  for (const auto& k : m.markers) {
    if (k.ns == "objectives") objectives = static_cast<int>(k.points.size());
    if (k.ns == "bodies") ++bodies;
    if (k.ns != "frusta") continue;
    ++frusta;
    EXPECT_EQ(k.points.size(), 16U);  // one camera: 8 segments
    const bool sees = k.id != 2;
    EXPECT_EQ(k.color.g > k.color.r, sees) << k.id;
    // The apex is the camera (identity extrinsic: the state's position); the base 1 m ahead.
    EXPECT_DOUBLE_EQ(k.points[0].z, r.trajectory(k.id).pose().position().z());
  }
  EXPECT_EQ(objectives, 1);
  EXPECT_EQ(bodies, 3);
  EXPECT_EQ(frusta, 3);
}

TEST(RosMessagesTest, DiagnosticsSayTheOutcomeOrTheError) {
  const v1::PlanResponse r = TwoStateResponse();
  Report rep;
  rep.code = "OK";
  rep.response = &r;
  rep.round_trip = 0.25;
  std_msgs::Header h;
  auto d = DiagnosticsMsg(rep, h);
  ASSERT_EQ(d.status.size(), 1U);
  EXPECT_EQ(d.status[0].level, diagnostic_msgs::DiagnosticStatus::OK);
  EXPECT_EQ(d.status[0].message, "CONVERGED");
  rep.response = nullptr;
  rep.code = "FAILED_PRECONDITION";
  rep.message = "goal: in collision";
  d = DiagnosticsMsg(rep, h);
  EXPECT_EQ(d.status[0].level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_EQ(d.status[0].message, "FAILED_PRECONDITION: goal: in collision");
}

TEST(BridgeOptionsTest, EachInvalidParameterIsNamed) {
  EXPECT_EQ(BridgeOptions().Validate(), "");
  const auto error = [](const std::function<void(BridgeOptions*)>& f) {
    BridgeOptions o;
    f(&o);
    return o.Validate();
  };
  EXPECT_EQ(error([](BridgeOptions* o) { o->period = 0; }), "~period: must be > 0, got 0");
  EXPECT_EQ(error([](BridgeOptions* o) { o->replan_distance = -1; }).rfind("~replan_distance", 0),
            0U);
  EXPECT_EQ(error([](BridgeOptions* o) { o->frame_id = ""; }), "~frame_id: must not be empty");
  EXPECT_EQ(error([](BridgeOptions* o) { o->servers = {"nohost"}; }).rfind("~server:", 0), 0U);
  EXPECT_EQ(error([](BridgeOptions* o) { o->deadline = std::nan(""); }).rfind("~deadline", 0), 0U);
  EXPECT_EQ(error([](BridgeOptions* o) { o->time_budget = 20; }).rfind("~time_budget", 0), 0U);
  EXPECT_EQ(error([](BridgeOptions* o) { o->goal_tolerance = -0.1; }).rfind("~goal_tol", 0), 0U);
}

TEST(ReplanClockTest, ReplansAtANewGoalAfterThePeriodAndAfterProgressOnly) {
  BridgeOptions o;
  o.period = 2.0;
  o.replan_distance = 1.0;
  o.goal_tolerance = 0.3;
  ReplanClock clock(o);
  const Eigen::Vector3d at(0, 0, 0);
  EXPECT_EQ(clock.Due(0, at), "");  // no goal
  clock.NewGoal({5, 0, 0});
  EXPECT_EQ(clock.Due(0, at), "new goal");
  clock.Planned(0, at);
  EXPECT_EQ(clock.Due(1.9, {0.9, 0, 0}), "");
  EXPECT_EQ(clock.Due(1.9, {1.0, 0, 0}), "progress");
  EXPECT_EQ(clock.Due(2.0, at), "period");
  clock.Planned(2.0, {1, 0, 0});
  EXPECT_EQ(clock.Due(3.0, {1.5, 0, 0}), "");
  EXPECT_EQ(clock.Due(3.0, {4.8, 0, 0}), "");  // reached: never replans there
  EXPECT_TRUE(clock.Reached({4.8, 0, 0}));
  clock.NewGoal({5, 0, 0});
  EXPECT_EQ(clock.Due(3.0, {1.5, 0, 0}), "new goal");
}

// A tf transform maps child-frame coordinates into the parent: a quarter turn about z and a shift.
TEST(RosMessagesTest, ATransformMapsChildCoordinatesIntoTheParent) {
  geometry_msgs::Transform t;
  t.translation.x = 2;
  t.translation.y = -1;
  t.translation.z = 0.5;
  t.rotation.w = 2 * std::cos(M_PI / 4);  // not unit: normalized
  t.rotation.z = 2 * std::sin(M_PI / 4);
  const Eigen::Isometry3d iso = IsometryOf(t);
  EXPECT_TRUE((iso * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(2, 0, 0.5), 1e-12));
  EXPECT_TRUE((iso * Eigen::Vector3d(0, 1, 1)).isApprox(Eigen::Vector3d(1, -1, 1.5), 1e-12));
  std::vector<Eigen::Vector3f> pts = {{1, 0, 0}, {0, 0, 0}};
  TransformPoints(iso, &pts);
  EXPECT_TRUE(pts[0].isApprox(Eigen::Vector3f(2, 0, 0.5), 1e-6f));
  EXPECT_TRUE(pts[1].isApprox(Eigen::Vector3f(2, -1, 0.5), 1e-6f));
  EXPECT_EQ(BareFrame("/odom"), "odom");
  EXPECT_EQ(BareFrame("odom"), "odom");
  BridgeOptions o;
  o.tf_timeout = -1;
  EXPECT_EQ(o.Validate().rfind("~tf_timeout: must be >= 0", 0), 0U) << o.Validate();
}

TEST(BridgeOptionsTest, FramesCompareWithoutALeadingSlash) {
  EXPECT_TRUE(SameFrame("map", "map"));
  EXPECT_TRUE(SameFrame("/map", "map"));
  EXPECT_TRUE(SameFrame("map", "/map"));
  EXPECT_FALSE(SameFrame("odom", "map"));
  EXPECT_FALSE(SameFrame("//map", "map"));  // one slash, as tf2 strips it
  EXPECT_FALSE(SameFrame("", "map"));
}

TEST(BridgeOptionsTest, AnInputIsStaleOnlyPastMaxAgeAndTheReasonSaysSo) {
  EXPECT_EQ(Staleness("odom", 10.0, 6.0, 5.0), "");
  EXPECT_EQ(Staleness("odom", 11.0, 6.0, 5.0), "");  // at the limit: still current
  const std::string why = Staleness("odom", 13.25, 6.0, 5.0);
  EXPECT_EQ(why,
            "odom: stale, its last message arrived 7.25 s ago (~max_age 5 s); not planning "
            "from it");
  BridgeOptions o;
  o.max_age = 0;
  EXPECT_EQ(o.Validate().rfind("~max_age: must be > 0", 0), 0U) << o.Validate();
  o = BridgeOptions();
  o.min_map_points = -1;
  EXPECT_EQ(o.Validate().rfind("~min_map_points: must be >= 0", 0), 0U) << o.Validate();
  o = BridgeOptions();
  o.diagnostics_period = std::nan("");
  EXPECT_EQ(o.Validate().rfind("~diagnostics_period: must be > 0", 0), 0U) << o.Validate();
}

TEST(RosMessagesTest, PlansAndInputsHaveTheirOwnStatusNames) {
  std_msgs::Header h;
  const auto input = StateMsg(diagnostic_msgs::DiagnosticStatus::WARN, "odom: stale", h);
  ASSERT_EQ(input.status.size(), 1U);
  EXPECT_EQ(input.status[0].name, "aquavis_ros_bridge: input");
  Report rep;
  rep.code = "UNAVAILABLE";
  const auto plan = DiagnosticsMsg(rep, h);
  ASSERT_EQ(plan.status.size(), 1U);
  EXPECT_EQ(plan.status[0].name, "aquavis_ros_bridge: plan");
  EXPECT_EQ(plan.status[0].level, diagnostic_msgs::DiagnosticStatus::ERROR);
}

// ---- the node on loopback ---------------------------------------------------------------------

// What the node published, as it arrives.
struct Seen {
  int paths = 0, diagnostics = 0, inputs = 0;
  nav_msgs::Path path;
  geometry_msgs::PoseArray waypoints;
  visualization_msgs::MarkerArray markers;
  diagnostic_msgs::DiagnosticStatus status;  // the last "aquavis_ros_bridge: plan"
  diagnostic_msgs::DiagnosticStatus input;   // the last "aquavis_ros_bridge: input"
};

bool SpinUntil(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::Duration(0.02).sleep();
  }
  return done();
}

// The pillar of points the map holds: a cylinder of radius 0.3 at (3, 0.9), 0 <= z <= 2, points
// 5 cm apart; its points are the features too (the paper's setting).
std::vector<Eigen::Vector3f> Pillar() {
  std::vector<Eigen::Vector3f> p;
  for (int k = 0; k <= 40; ++k) {
    for (int a = 0; a < 38; ++a) {
      const double t = 2 * M_PI * a / 38;
      p.emplace_back(3 + 0.3 * std::cos(t), 0.9 + 0.3 * std::sin(t), 0.05 * k);
    }
  }
  return p;
}

class RosLoopback : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* server = std::getenv("AQUAVIS_ROS_SERVER");
    if (server == nullptr || !ros::isInitialized()) {
      GTEST_SKIP() << "run by tests/client/ros_bridge_test.sh (roscore and a server on loopback)";
    }
    client::ClientOptions co;
    co.servers = {server};
    co.deadline = 60;
    grpc::Status st;
    client_ = client::Client::Create(co, &st);
    ASSERT_TRUE(client_) << st.error_message();
    ros::NodeHandle nh;
    subs_.push_back(nh.subscribe<nav_msgs::Path>("/aquavis_ros_bridge/plan", 10,
                                                 [this](const nav_msgs::Path::ConstPtr& m) {
                                                   seen_.path = *m;
                                                   ++seen_.paths;
                                                 }));
    subs_.push_back(nh.subscribe<geometry_msgs::PoseArray>(
        "/aquavis_ros_bridge/waypoints", 10,
        [this](const geometry_msgs::PoseArray::ConstPtr& m) { seen_.waypoints = *m; }));
    subs_.push_back(nh.subscribe<visualization_msgs::MarkerArray>(
        "/aquavis_ros_bridge/markers", 10,
        [this](const visualization_msgs::MarkerArray::ConstPtr& m) { seen_.markers = *m; }));
    subs_.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) {
            if (s.name == "aquavis_ros_bridge: input") {
              seen_.input = s;
              ++seen_.inputs;
            }
            if (s.name != "aquavis_ros_bridge: plan") continue;
            seen_.status = s;
            ++seen_.diagnostics;
          }
        }));
    odom_ = nh.advertise<nav_msgs::Odometry>("/odom", 1, true);
    map_ = nh.advertise<sensor_msgs::PointCloud2>("/map/obstacles", 1, true);
    goal_ = nh.advertise<geometry_msgs::PoseStamped>("/goal", 1, true);
    // The node connected to each of this test's publishers before anything is published: messages
    // on separate topics are not ordered, so a goal must not overtake the map it is meant for.
    ASSERT_TRUE(SpinUntil(
        [&] {
          return odom_.getNumSubscribers() > 0 && map_.getNumSubscribers() > 0 &&
                 goal_.getNumSubscribers() > 0;
        },
        30));
  }

  void Odometry(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    nav_msgs::Odometry m;
    m.header.frame_id = "map";
    m.header.stamp = ros::Time::now();
    m.pose.pose = PoseMsg(p, q);
    odom_.publish(m);
  }
  void Goal(const Eigen::Vector3d& g, const std::string& frame = "map") {
    geometry_msgs::PoseStamped m;
    m.header.frame_id = frame;
    m.pose = PoseMsg(g, Eigen::Quaterniond::Identity());
    goal_.publish(m);
  }
  // The request the bridge is expected to send, built here from the launch arguments the
  // script gives (robot aqua2, states 20, time_budget 8, objectives ahead only).
  v1::PlanRequest Expected(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                           const Eigen::Vector3d& goal, const std::vector<Eigen::Vector3f>& cloud,
                           const v1::ObjectiveMemory& memory) const {
    v1::PlanRequest r;
    r.mutable_robot()->set_preset("aqua2");
    r.mutable_options()->set_states(20);
    r.mutable_options()->set_time_budget(8);
    r.mutable_options()->set_objectives_ahead_only(true);
    *r.mutable_start() = v1::ToProto(p, q);
    *r.mutable_goal() = v1::ToProto(goal);
    r.mutable_scene()->mutable_obstacle_cloud()->set_xyz(v1::PackCloud(cloud));
    *r.mutable_memory() = memory;
    return r;
  }
  // The node's latest plan is the direct call's: every pose, waypoint and roll.
  void ExpectPublished(const v1::PlanResponse& direct) {
    ASSERT_GT(direct.trajectory_size(), 0) << direct.reason();
    ASSERT_EQ(seen_.path.poses.size(), static_cast<std::size_t>(direct.trajectory_size()));
    EXPECT_EQ(seen_.path.header.frame_id, "map");
    for (int i = 0; i < direct.trajectory_size(); ++i) {
      const auto& a = seen_.path.poses[i].pose;
      const v1::Pose& b = direct.trajectory(i).pose();
      EXPECT_NEAR(a.position.x, b.position().x(), 1e-9) << i;
      EXPECT_NEAR(a.position.y, b.position().y(), 1e-9) << i;
      EXPECT_NEAR(a.position.z, b.position().z(), 1e-9) << i;
      EXPECT_NEAR(
          std::abs(a.orientation.w * b.orientation().w() + a.orientation.x * b.orientation().x() +
                   a.orientation.y * b.orientation().y() + a.orientation.z * b.orientation().z()),
          1.0, 1e-9)
          << i;
    }
    SpinUntil([&] { return seen_.waypoints.poses.size() == std::size_t(direct.waypoints_size()); },
              5);
    ASSERT_EQ(seen_.waypoints.poses.size(), static_cast<std::size_t>(direct.waypoints_size()));
    for (int i = 0; i < direct.waypoints_size(); ++i) {
      EXPECT_NEAR(seen_.waypoints.poses[i].position.x, direct.waypoints(i).position().x(), 1e-9);
      EXPECT_NEAR(seen_.waypoints.poses[i].position.z, direct.waypoints(i).position().z(), 1e-9);
      EXPECT_NEAR(RollOf(seen_.waypoints.poses[i].orientation), direct.waypoints(i).roll(), 1e-9);
    }
  }

  std::unique_ptr<client::Client> client_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher odom_, map_, goal_;
  Seen seen_;
};

TEST_F(RosLoopback, PublishesThePlanOfADirectCallAndCarriesTheMemory) {
  const std::vector<Eigen::Vector3f> cloud = Pillar();
  const Eigen::Vector3d start(0, 0, 1), goal(6, 0, 1);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  Odometry(start, q);
  map_.publish(Cloud(cloud));
  Goal(goal);
  ASSERT_TRUE(SpinUntil([&] { return seen_.paths >= 1; }, 90)) << seen_.status.message;

  v1::PlanResponse direct;
  ASSERT_TRUE(client_->Plan(Expected(start, q, goal, cloud, {}), &direct).ok());
  ExpectPublished(direct);
  EXPECT_GT(direct.objectives_size(), 0);  // the pillar's points are features
  ASSERT_TRUE(SpinUntil([&] { return seen_.diagnostics > 0 && !seen_.status.values.empty(); }, 5));
  EXPECT_EQ(seen_.status.message.rfind(v1::PlanResponse::Outcome_Name(direct.outcome()), 0), 0U);
  std::map<std::string, std::string> values;
  for (const auto& kv : seen_.status.values) values[kv.key] = kv.value;
  EXPECT_EQ(values["outcome"], v1::PlanResponse::Outcome_Name(direct.outcome()));
  EXPECT_NEAR(std::stod(values["m"]), direct.metrics().m(), 1e-5);
  EXPECT_EQ(values["obstacle_points"], std::to_string(cloud.size()));
  EXPECT_GT(std::stod(values["round_trip"]), 0);
  int objectives = -1, frusta = 0;
  for (const auto& m : seen_.markers.markers) {
    if (m.ns == "objectives") objectives = static_cast<int>(m.points.size());
    if (m.ns == "frusta") ++frusta;
  }
  EXPECT_EQ(objectives, direct.objectives_size());
  EXPECT_EQ(frusta, direct.trajectory_size());  // aqua2: one camera per state

  // Moved along the plan, the pillar out of the sensor's range (the map now a sparse floor far
  // below, no cluster in it), a new goal: the objectives can come only from the first answer's
  // memory, which the bridge carries.
  const v1::Pose& mid = direct.trajectory(6).pose();
  const Eigen::Vector3d p2 = v1::ToEigen(mid.position()), goal2(6, -1, 1.5);
  const Eigen::Quaterniond q2 = v1::ToEigen(mid.orientation());
  std::vector<Eigen::Vector3f> floor;
  for (int i = 0; i < 12; ++i) floor.emplace_back(float(i), 0, -20);
  Odometry(p2, q2);
  map_.publish(Cloud(floor));
  ros::Duration(0.3).sleep();  // odometry first, then the goal that triggers the plan
  SpinUntil([] { return false; }, 0.3);
  Goal(goal2);
  ASSERT_TRUE(SpinUntil([&] { return seen_.paths >= 2; }, 90)) << seen_.status.message;
  v1::PlanResponse direct2;
  ASSERT_TRUE(client_->Plan(Expected(p2, q2, goal2, floor, direct.memory()), &direct2).ok());
  EXPECT_GT(direct2.objectives_size(), 0);
  ExpectPublished(direct2);
  objectives = -1;
  for (const auto& m : seen_.markers.markers) {
    if (m.ns == "objectives") objectives = static_cast<int>(m.points.size());
  }
  EXPECT_EQ(objectives, direct2.objectives_size());
}

TEST_F(RosLoopback, AFailedPlanPublishesNothingButItsDiagnostics) {
  Odometry({0, 0, 1}, Eigen::Quaterniond::Identity());
  map_.publish(Cloud(Pillar()));
  const int before = seen_.paths;
  SpinUntil([] { return false; }, 1.0);  // the latched plan of the test before, if any
  const int latched = seen_.paths;
  seen_.diagnostics = 0;
  Goal({3, 0.9, 1});  // inside the pillar
  ASSERT_TRUE(
      SpinUntil([&] { return seen_.status.level == diagnostic_msgs::DiagnosticStatus::ERROR; }, 60))
      << seen_.status.message;
  EXPECT_EQ(seen_.status.message.rfind("FAILED_PRECONDITION: goal", 0), 0U) << seen_.status.message;
  SpinUntil([] { return false; }, 0.5);
  EXPECT_EQ(seen_.paths, latched) << before;

  Odometry({0, 0, 1}, Eigen::Quaterniond::Identity());  // current for the seconds below
  Goal({6, 0, 1}, "nowhere");                           // a frame tf does not know
  ASSERT_TRUE(SpinUntil(
      [&] {
        return seen_.input.message.find(
                   "goal: refused, no transform from header.frame_id 'nowhere' to ~frame_id "
                   "'map': ") == 0;
      },
      10))
      << seen_.input.message;
  EXPECT_EQ(seen_.input.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(seen_.paths, latched);
  // The refusal stays the input status through the ticks and the diagnostics period that follow
  // (until a goal is taken: the next test's).
  const int inputs = seen_.inputs;
  SpinUntil([] { return false; }, 1.5);
  EXPECT_GT(seen_.inputs, inputs);
  EXPECT_EQ(seen_.input.message.rfind("goal: refused, no transform", 0), 0U) << seen_.input.message;
}

// A map too small to trust is not planned from: a WARN on the input status, repeated at the
// diagnostics period (1 s) while nothing changes, no plan; "/map" is the frame "map".
TEST_F(RosLoopback, ANearEmptyMapIsRefusedOnTheInputStatusAtASteadyRate) {
  Odometry({0, 0, 1}, Eigen::Quaterniond::Identity());
  map_.publish(Cloud({{5, 5, 5}, {6, 5, 5}, {7, 5, 5}}));
  SpinUntil([] { return false; }, 0.5);
  const int paths = seen_.paths;
  Goal({6, 0, 1});
  ASSERT_TRUE(SpinUntil(
      [&] {
        return seen_.input.message.rfind("map/obstacles: 3 points, fewer than ~min_map_points 10",
                                         0) == 0;
      },
      10))
      << seen_.input.message;
  EXPECT_EQ(seen_.input.level, diagnostic_msgs::DiagnosticStatus::WARN);
  const int before = seen_.inputs;
  SpinUntil([] { return false; }, 3.2);
  EXPECT_GE(seen_.inputs - before, 2);  // about one a second, with nothing new to say
  EXPECT_LE(seen_.inputs - before, 5);
  EXPECT_EQ(seen_.paths, paths);
  // The pillar, stamped "/map": taken as "map", and the plan follows.
  Odometry({0, 0, 1}, Eigen::Quaterniond::Identity());
  sensor_msgs::PointCloud2 c = Cloud(Pillar());
  c.header.frame_id = "/map";
  map_.publish(c);
  SpinUntil([] { return false; }, 0.3);
  Goal({6, 0.2, 1}, "/map");
  ASSERT_TRUE(SpinUntil([&] { return seen_.paths > paths; }, 90)) << seen_.input.message;
}

// Odometry, map and goal in another frame, "vehicle_odom", that a static transform relates to
// "map" (a 143-degree turn about a skewed axis and a shift): the bridge plans in "map" from the
// transformed inputs, the start, goal and pillar where the transform puts them.
TEST_F(RosLoopback, InputsInAnotherFrameAreTransformedThroughTf) {
  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = "map";
  t.child_frame_id = "vehicle_odom";
  t.transform.translation.x = 1.5;
  t.transform.translation.y = -0.5;
  t.transform.translation.z = 0.25;
  // A large rotation about a skewed axis (roll, pitch and yaw all far from 0), not a quarter turn.
  const Eigen::Quaterniond r(Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, 2, -1).normalized()));
  t.transform.rotation.w = r.w();
  t.transform.rotation.x = r.x();
  t.transform.rotation.y = r.y();
  t.transform.rotation.z = r.z();
  broadcaster.sendTransform(t);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(buffer.canTransform("map", "vehicle_odom", ros::Time(0), ros::Duration(10)));
  const Eigen::Isometry3d to_map =
      IsometryOf(buffer.lookupTransform("map", "vehicle_odom", ros::Time(0)).transform);
  // In "map": start (0, 0, 1) facing +x, the pillar, goal (6, -0.4, 1); sent in "vehicle_odom".
  const Eigen::Isometry3d to_local = to_map.inverse();
  std::vector<Eigen::Vector3f> local = Pillar();
  TransformPoints(to_local, &local);
  const Eigen::Vector3d start_local = to_local * Eigen::Vector3d(0, 0, 1);
  const Eigen::Quaterniond q_local(to_local.linear());
  const Eigen::Vector3d goal_local = to_local * Eigen::Vector3d(6, -0.4, 1);
  nav_msgs::Odometry odom;
  odom.header.frame_id = "vehicle_odom";
  odom.header.stamp = ros::Time::now();
  odom.pose.pose = PoseMsg(start_local, q_local);
  // The node's own tf listener may hear the static transform after this test's did (a loaded
  // machine): odometry it refuses for want of a transform is sent again, a few times.
  for (int attempt = 0; attempt < 20; ++attempt) {
    odom.header.stamp = ros::Time::now();
    odom_.publish(odom);
    SpinUntil([] { return false; }, 0.4);
    if (seen_.input.message.rfind("odom: refused, no transform", 0) != 0) break;
  }
  EXPECT_NE(seen_.input.message.rfind("odom: refused", 0), 0U) << seen_.input.message;
  sensor_msgs::PointCloud2 c = Cloud(local);
  c.header.frame_id = "/vehicle_odom";
  map_.publish(c);
  SpinUntil([] { return false; }, 0.3);
  const int paths = seen_.paths;
  Goal(goal_local, "vehicle_odom");
  ASSERT_TRUE(SpinUntil([&] { return seen_.paths > paths; }, 90)) << seen_.input.message;
  // The plan starts at the start and ends at the goal as "map" has them, and keeps clear of
  // the pillar where "map" has it (radius 0.3 m, the body's half-size and more beyond).
  ASSERT_FALSE(seen_.path.poses.empty());
  EXPECT_EQ(seen_.path.header.frame_id, "map");
  const auto& first = seen_.path.poses.front().pose;
  const auto& last = seen_.path.poses.back().pose.position;
  EXPECT_NEAR(first.position.x, 0, 1e-6);
  EXPECT_NEAR(first.position.y, 0, 1e-6);
  EXPECT_NEAR(first.position.z, 1, 1e-6);
  EXPECT_NEAR(std::abs(first.orientation.w), 1, 1e-6);
  EXPECT_NEAR(last.x, 6, 1e-6);
  EXPECT_NEAR(last.y, -0.4, 1e-6);
  EXPECT_NEAR(last.z, 1, 1e-6);
  for (const auto& p : seen_.path.poses) {
    EXPECT_GT(std::hypot(p.pose.position.x - 3, p.pose.position.y - 0.9), 0.3 + 0.3)
        << p.pose.position.x << ", " << p.pose.position.y;
  }
}

// Odometry and a map whose publisher went quiet are not planned from: the goal that comes more
// than ~max_age (5 s) later gets a stale-input WARN and no plan.
TEST_F(RosLoopback, StaleOdometryIsNotPlannedFrom) {
  Odometry({0, 0, 1}, Eigen::Quaterniond::Identity());
  map_.publish(Cloud(Pillar()));
  SpinUntil([] { return false; }, 5.6);
  const int paths = seen_.paths;
  Goal({6, -0.3, 1});
  ASSERT_TRUE(SpinUntil([&] { return seen_.input.message.rfind("odom: stale", 0) == 0; }, 10))
      << seen_.input.message;
  EXPECT_EQ(seen_.input.level, diagnostic_msgs::DiagnosticStatus::WARN);
  SpinUntil([] { return false; }, 1.0);
  EXPECT_EQ(seen_.paths, paths);
}

// Last: its latched free-space message stays with the node.
TEST_F(RosLoopback, FreeSpaceTravelsAsObservationsAndTheUnknownShareIsReported) {
  ros::NodeHandle nh;
  ros::Publisher free = nh.advertise<sensor_msgs::PointCloud2>("/map/free_space", 1, true);
  ASSERT_TRUE(SpinUntil([&] { return free.getNumSubscribers() > 0; }, 30));
  // Observed water: x in [-1, 2.5], |y| <= 1, z in [0, 2], a point every 0.1 m; the goal at
  // x = 6 lies far beyond it.
  std::vector<Eigen::Vector3f> water;
  for (int i = -10; i <= 25; ++i) {
    for (int j = -10; j <= 10; ++j) {
      for (int k = 0; k <= 20; ++k) water.emplace_back(0.1f * i, 0.1f * j, 0.1f * k);
    }
  }
  Odometry({0, 0, 1}, Eigen::Quaterniond::Identity());
  map_.publish(Cloud(Pillar()));
  free.publish(Cloud(water));
  SpinUntil([] { return false; }, 0.5);
  const int before = seen_.paths;
  seen_.status.values.clear();
  Goal({6, 0, 1});
  ASSERT_TRUE(SpinUntil([&] { return seen_.paths > before; }, 90)) << seen_.status.message;
  // The plan's own status (the periodic one may repeat the plan before until it arrives).
  ASSERT_TRUE(SpinUntil(
      [&] {
        for (const auto& kv : seen_.status.values) {
          if (kv.key == "unknown_overall") return true;
        }
        return false;
      },
      5))
      << seen_.status.message;
  std::map<std::string, std::string> values;
  for (const auto& kv : seen_.status.values) values[kv.key] = kv.value;
  ASSERT_TRUE(values.count("unknown_overall")) << seen_.status.message;
  const double overall = std::stod(values["unknown_overall"]);
  EXPECT_GT(overall, 0.2);  // the plan's second half is beyond the water
  EXPECT_LT(overall, 0.9);  // its start is inside it
  EXPECT_EQ(std::stod(values["unknown_worst"]), 1.0);
  EXPECT_GE(std::stoi(values["unknown_worst_segment"]), 10);  // of 19, towards the goal
}

}  // namespace
}  // namespace aquavis::ros_bridge

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (std::getenv("AQUAVIS_ROS_SERVER") != nullptr) {
    ros::init(argc, argv, "aquavis_ros_bridge_check", ros::init_options::AnonymousName);
    ros::Time::init();
  } else {
    ros::Time::init();
  }
  return RUN_ALL_TESTS();
}
