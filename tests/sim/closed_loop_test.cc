// The closed loop against the real aquavis-server on loopback: sense, map, replan through the
// client library's session, follow.
#include "aquavis/sim/closed_loop.h"

#include <gtest/gtest.h>

#include <tuple>

#include "server_process.h"

namespace aquavis::sim {
namespace {

std::unique_ptr<client::Client> Connect(const testing::ServerProcess& server) {
  client::ClientOptions o;
  o.servers = {server.address()};
  o.deadline = 60;
  grpc::Status error;
  auto c = client::Client::Create(o, &error);
  EXPECT_NE(c, nullptr) << error.error_message();
  return c;
}

// Pillars cut short: the goal 5 m along the line, past the first pillar.
SimWorld ShortPillars() {
  SimWorld w = PillarsWorld();
  w.legs = {{Eigen::Vector3d(5, 0, 0), "pass"}};
  return w;
}

TEST(ClosedLoopTest, AShortRunReachesItsGoalSafelyAndSensesObjectives) {
  testing::ServerProcess server({"--workers", "1"});
  auto client = Connect(server);
  ASSERT_NE(client, nullptr);
  ClosedLoopOptions o;
  o.timeout = 60;
  // A fixed planning time and a generous budget, as in RunsAreRepeatable: with the measured
  // round trip, a CI machine under load once predicted starts inside the tracking margin (twice
  // FAILED_PRECONDITION, the driven path still clear); the measured latency has its own test below.
  o.latency = 0.25;
  o.plan_budget = 30;
  const ClosedLoopResult r = RunClosedLoop(client.get(), ShortPillars(), o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.reached) << "at t = " << r.time << " s, travelled " << r.travelled << " m";
  EXPECT_LT(r.time, 40.0);      // 5 m at 0.4 m/s is 12.5 s; detours and turns cost some more
  EXPECT_GE(r.travelled, 4.6);  // at least the straight distance less the goal radius
  ASSERT_GE(r.replans.size(), 3u);
  // Every plan is followed but at most one the follower's predicted path would take within
  // d_safe of the sensed map (a safe choice: the vehicle keeps its current plan). With the map's
  // rims kept a spot's margin (map_interpretation.h, step 5) the plans wrap the rims' boxes at
  // d_safe plus the tracking margin and one prediction came 8 mm inside d_safe.
  EXPECT_LE(r.failed_replans, 1);
  EXPECT_EQ(r.failed_replans, r.refused_tracking);
  for (const ReplanRecord& p : r.replans) {
    EXPECT_EQ(p.code, "OK");
    if (p.followed) {  // followed plans are safe at d_safe plus the tracking margin
      EXPECT_GE(p.plan_clearance, o.clearance + o.tracking_margin - 0.01);
    }
  }
  // The driven path, scored by the server: clear of the pillars at the requested clearance d_safe
  // (the plans keep d_safe plus the tracking margin) and in view of the features at some states.
  EXPECT_TRUE(r.driven.collision_free()) << r.driven.min_segment_clearance();
  for (int i = 0; i < r.driven.segment_clearance_size(); ++i) {
    if (r.driven.segment_clearance(i) < o.clearance) {
      ADD_FAILURE() << "t = " << r.samples[i].time << " s: segment " << i << " clears "
                    << r.driven.segment_clearance(i) << " m at "
                    << r.samples[i].pose.position.transpose() << " roll "
                    << r.samples[i].pose.Roll();
    }
  }
  for (const ReplanRecord& p : r.replans) {
    if (p.code != "OK")
      ADD_FAILURE() << "t = " << p.time << " " << p.code << " at " << p.start.position.transpose();
  }
  EXPECT_GE(r.driven.min_segment_clearance(), o.clearance - 1e-9);
  EXPECT_GT(r.driven.m(), 0.0);
  // The lidar saw the first pillar's patch and the session carried the objectives it found.
  EXPECT_GT(r.feature_m, 0.0);
  EXPECT_GE(r.memory.objectives_size(), 1);
  ASSERT_FALSE(r.samples.empty());
  EXPECT_LT((r.samples.back().pose.position - Eigen::Vector3d(5, 0, 0)).norm(), 0.3 + 1e-9);
}

// Tracking safety: what the vehicle drives keeps d_safe, in both modes, with and without
// objectives_ahead_only (false is the paper's formulation, whose plans pull the vehicle back and
// forth; its driven clearance was 0.579 m against d_safe 0.6 m before plans were checked for
// their predicted path).
class TrackingSafetyTest : public ::testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(TrackingSafetyTest, TheDrivenPathKeepsTheClearance) {
  const auto [aquanav, ahead_only] = GetParam();
  testing::ServerProcess server({"--workers", "1"});
  auto client = Connect(server);
  ASSERT_NE(client, nullptr);
  ClosedLoopOptions o;
  o.timeout = 40;
  o.aquanav = aquanav;
  o.objectives_ahead_only = ahead_only;
  const ClosedLoopResult r = RunClosedLoop(client.get(), ShortPillars(), o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_GE(r.samples.size(), 2u);
  EXPECT_GE(r.driven.min_segment_clearance(), o.clearance - 1e-9)
      << "refused " << r.refused_tracking << " of " << r.replans.size() << " plans";
  for (const ReplanRecord& p : r.replans) {
    if (p.followed) {
      EXPECT_GE(p.predicted_clearance, o.clearance);
    }
    if (p.refused_tracking) {
      EXPECT_LT(p.predicted_clearance, o.clearance);
    }
  }
  EXPECT_GT(r.travelled, 1.0);  // it moved: holding still is safe but not the point
}

INSTANTIATE_TEST_SUITE_P(BothModes, TrackingSafetyTest,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool()));

// The prediction is the vehicle model itself: driving the same waypoints gives the same poses.
TEST(ClosedLoopTest, ThePredictedPathIsTheDrivenOne) {
  Vehicle v(Pose::FromXyzRpy(0, 0, 0, 0, 0, 0));
  const std::vector<Waypoint> wps = {{{2, 1, 0}, 0.3}, {{4, -1, 0.5}, 0}};
  const std::vector<Pose> predicted = PredictPath(v, wps, 0.05, 0.1, 60);
  v.Follow(wps);
  ASSERT_GE(predicted.size(), 10u);
  for (std::size_t i = 1; i < predicted.size() && !v.done(); ++i) {
    v.Step(0.05);
    v.Step(0.05);
    if (v.done()) break;
    EXPECT_LT((v.pose().position - predicted[i].position).norm(), 1e-12) << i;
  }
}

TEST(ClosedLoopTest, RunsAreRepeatable) {
  testing::ServerProcess server({"--workers", "1"});
  auto client = Connect(server);
  ASSERT_NE(client, nullptr);
  ClosedLoopOptions o;
  o.timeout = 12;      // a part of the run is enough: every plan of it must repeat
  o.latency = 0.25;    // a fixed planning time: the measured one differs from run to run
  o.plan_budget = 30;  // no plan may stop at its budget (a loaded, sanitized build is slow)
  const ClosedLoopResult a = RunClosedLoop(client.get(), ShortPillars(), o);
  const ClosedLoopResult b = RunClosedLoop(client.get(), ShortPillars(), o);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].pose.position, b.samples[i].pose.position) << i;
    EXPECT_EQ(a.samples[i].features, b.samples[i].features) << i;
  }
  ASSERT_EQ(a.replans.size(), b.replans.size());
  EXPECT_EQ(a.memory.SerializeAsString(), b.memory.SerializeAsString());
}

// Unknown environments: the requests carry no primitive and no prior cloud, only what the lidar
// returned, and the map grows as the vehicle drives; the prior map is there only when asked for.
TEST(ClosedLoopTest, ThePlannerSeesOnlyWhatTheVehicleSensed) {
  const SimWorld w = ShortPillars();
  ClosedLoopOptions o;
  EXPECT_EQ(BaseRequest(w, o).scene().obstacles_size(), 0);
  EXPECT_TRUE(BaseRequest(w, o).scene().obstacle_cloud().xyz().empty());
  EXPECT_EQ(BaseRequest(w, o).scene().voxel_size(), o.obstacle_voxel);
  o.known_obstacles = true;
  EXPECT_EQ(BaseRequest(w, o).scene().obstacles_size(), int(w.prior.obstacles.size()));

  testing::ServerProcess server({"--workers", "1"});
  auto client = Connect(server);
  ASSERT_NE(client, nullptr);
  ClosedLoopOptions sensed;
  sensed.timeout = 8;
  sensed.latency = 0.2;
  const ClosedLoopResult r = RunClosedLoop(client.get(), w, sensed);
  ASSERT_GE(r.replans.size(), 3u);
  EXPECT_GT(r.replans.front().obstacle_points, 0);  // the first scan came before the first plan
  EXPECT_GT(r.replans.back().obstacle_points, r.replans.front().obstacle_points);
  EXPECT_LE(std::size_t(r.replans.back().obstacle_points), sensed.max_obstacle_points);
  EXPECT_GE(r.driven.min_segment_clearance(), sensed.clearance - 1e-9);
}

// Unknown space: with observation_voxel the free water the scans crossed travels with every
// plan, and each answer says how much of it lies where no scan looked. The lidar looks forward
// and down (40 degrees) to 6 m: the body's back at the start and the plan's far end are unseen,
// the water just ahead is seen. The plans themselves do not change (the planner's test).
TEST(ClosedLoopTest, ScansSayWhereTheyLookedAndEveryPlanReportsUnknownSpace) {
  testing::ServerProcess server({"--workers", "1"});
  auto client = Connect(server);
  ASSERT_NE(client, nullptr);
  ClosedLoopOptions o;
  o.timeout = 8;
  o.latency = 0.2;
  o.observation_voxel = 0.3;
  const ClosedLoopResult r = RunClosedLoop(client.get(), ShortPillars(), o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_GE(r.replans.size(), 3u);
  int measured = 0;
  double sum = 0;
  for (const ReplanRecord& p : r.replans) {
    if (p.code != "OK" || p.waypoints.empty()) continue;
    ++measured;
    EXPECT_GE(p.unknown_overall, 0.0);
    EXPECT_LE(p.unknown_overall, p.unknown_worst);
    EXPECT_LE(p.unknown_worst, 1.0);
    sum += p.unknown_overall;
  }
  ASSERT_GE(measured, 3);
  EXPECT_GT(sum / measured, 0.02);
  EXPECT_LT(sum / measured, 0.98);
  ClosedLoopOptions none = o;
  none.observation_voxel = 0;
  const ClosedLoopResult n = RunClosedLoop(client.get(), ShortPillars(), none);
  ASSERT_FALSE(n.replans.empty());
  EXPECT_EQ(n.replans.front().unknown_overall, -1);  // nothing sent, nothing measured
}

// Planning takes time: a plan asked for at t starts from the pose predicted for t + latency and
// is adopted then; the vehicle moved on its current plan in between, exactly as predicted.
TEST(ClosedLoopTest, PlansStartWhereTheVehicleWillBeWhenTheyArrive) {
  testing::ServerProcess server({"--workers", "1"});
  auto client = Connect(server);
  ASSERT_NE(client, nullptr);
  ClosedLoopOptions o;
  o.timeout = 15;
  o.latency = 1.0;
  const ClosedLoopResult r = RunClosedLoop(client.get(), ShortPillars(), o);
  ASSERT_GE(r.replans.size(), 4u);
  int moved = 0;
  for (const ReplanRecord& p : r.replans) {
    EXPECT_EQ(p.latency, 1.0);
    EXPECT_LT(p.start_error, 1e-9) << "t = " << p.time;
    // The sample at the request's time (scans every 0.5 s, replans on 2 s marks).
    for (const ClosedLoopSample& s : r.samples) {
      if (std::abs(s.time - p.time) < 1e-9)
        moved += (s.pose.position - p.start.position).norm() > 0.2;
    }
  }
  EXPECT_GE(moved, int(r.replans.size()) - 2);  // all but the first (the vehicle held still)
  // The measured round trip is what enters simulated time by default.
  ClosedLoopOptions measured;
  measured.timeout = 4;
  const ClosedLoopResult m = RunClosedLoop(client.get(), ShortPillars(), measured);
  ASSERT_FALSE(m.replans.empty());
  for (const ReplanRecord& p : m.replans) EXPECT_EQ(p.latency, p.round_trip);
}

TEST(ClosedLoopTest, AnUnreachableServerIsNeverFollowedAndTheVehicleHolds) {
  // A server that is started and stopped again: its port refuses connections.
  std::string address;
  {
    testing::ServerProcess server;
    address = server.address();
  }
  client::ClientOptions o;
  o.servers = {address};
  o.deadline = 2;
  o.max_attempts = 1;
  grpc::Status error;
  auto client = client::Client::Create(o, &error);
  ASSERT_NE(client, nullptr) << error.error_message();
  ClosedLoopOptions lo;
  lo.timeout = 6;
  const ClosedLoopResult r = RunClosedLoop(client.get(), ShortPillars(), lo);
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.travelled, 0.0);  // no plan, no motion
  ASSERT_FALSE(r.replans.empty());
  EXPECT_EQ(r.failed_replans, int(r.replans.size()));
  for (const ReplanRecord& p : r.replans) {
    EXPECT_EQ(p.code, "UNAVAILABLE");
    EXPECT_FALSE(p.followed);
  }
  EXPECT_FALSE(r.error.empty());  // the final evaluation could not be made either
}

}  // namespace
}  // namespace aquavis::sim
