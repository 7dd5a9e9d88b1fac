// The experiments' report is rendered from data (sim/experiments/report.h): every setting it
// states follows the options the runs were given, and every claim about the results follows the
// results. Runs are made up here; no server.
#include "report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "statistics.h"

namespace aquavis::sim::experiments {
namespace {

// Options unlike the defaults in every setting the introduction states.
ClosedLoopOptions Unusual() {
  ClosedLoopOptions o;
  o.vehicle.speed = 0.7;
  o.vehicle.max_turn_rate = 0.9;
  o.vehicle.max_roll_rate = 0.8;
  o.scan_period = 0.7;
  o.lidar.hfov = 100 * 3.14159265358979323846 / 180;
  o.lidar.vfov = 70 * 3.14159265358979323846 / 180;
  o.lidar.horizontal_rays = 81;
  o.lidar.vertical_rays = 61;
  o.lidar.range = 9;
  o.lidar.mount.linear() =
      Eigen::AngleAxisd(25 * 3.14159265358979323846 / 180, Eigen::Vector3d::UnitY())
          .toRotationMatrix();
  o.obstacle_voxel = 0.15;
  o.max_obstacle_points = 41000;
  o.map_voxel = 0.07;
  o.max_map_points = 33000;
  o.replan_period = 3.0;
  o.extraction.eps = 0.35;
  o.extraction.min_points = 7;
  o.extraction.memory_capacity = 9;
  o.extraction.merge_radius = 0.8;
  o.min_features = 6;
  o.tracking_margin = 0.25;
  o.clearance = 0.55;
  o.waypoint_spacing = 0.45;
  return o;
}

LoopRun MadeUp(const ClosedLoopOptions& o, std::vector<double> latencies, bool all = false,
               bool reached = true) {
  LoopRun r{"pillars", "AquaVis", all, o, {}};
  r.result.reached = reached;
  for (double l : latencies) {
    ReplanRecord p;
    p.latency = l;
    r.result.replans.push_back(p);
  }
  return r;
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ExperimentReportTest, TheIntroductionStatesTheRunsSettings) {
  const ClosedLoopOptions o = Unusual();
  const std::string md = LoopIntroduction({MadeUp(o, {0.2, 0.4})}, ClosedLoopOptions());
  for (const char* part :
       {"(0.7 m/s; turn and roll rates at most 0.9 and 0.8 rad/s)", "Every 0.7 s the lidar",
        "100 x 70 degrees, tilted down 25 degrees, 81 x 61 rays, 9 m", "0.15 m voxels",
        "at most 41000 points", "feature map (0.07 m, at most 33000 points)", "Every 3.0 s",
        "DBSCAN 0.35 m / 7 points, 9 objectives, 0.80 m merge", "at least 6 feature points",
        "at most 2.1 m"}) {
    EXPECT_TRUE(Has(md, part)) << "missing \"" << part << "\" in\n" << md;
  }
  // The defaults appear nowhere: nothing is a literal.
  for (const char* part : {"0.4 m/s", "DBSCAN 0.20", "60000", "Every 2.0 s", "Every 0.5 s",
                           "tilted down 40", "at least 5 feature"}) {
    EXPECT_FALSE(Has(md, part)) << "\"" << part << "\" in\n" << md;
  }
}

TEST(ExperimentReportTest, TheDefaultsAreWhatTheDefaultOptionsSay) {
  const ClosedLoopOptions o;
  const std::string md = LoopIntroduction({}, o);
  EXPECT_TRUE(Has(md, "DBSCAN 0.20 m / 5 points, 15 objectives, 0.50 m merge")) << md;
  EXPECT_TRUE(Has(md, "tilted down 40 degrees")) << md;
}

TEST(ExperimentReportTest, ThePeriodsClaimFollowsTheMeasuredRoundTrips) {
  const ClosedLoopOptions o = Unusual();  // a 3 s period
  const std::string shorter = LoopIntroduction({MadeUp(o, {0.3, 1.25}), MadeUp(o, {2.5})}, o);
  EXPECT_TRUE(Has(shorter, "longer than every measured round trip (the longest of 3, 2.500 s)"))
      << shorter;
  const std::string longer = LoopIntroduction({MadeUp(o, {0.3, 3.5})}, o);
  EXPECT_FALSE(Has(longer, "longer than every measured round trip")) << longer;
  EXPECT_TRUE(Has(longer, "The longest of the 2 measured round trips, 3.500 s, is not shorter"))
      << longer;
  const std::string none = LoopIntroduction({MadeUp(o, {})}, o);
  EXPECT_FALSE(Has(none, "round trips,")) << none;
  EXPECT_FALSE(Has(none, "longer than every")) << none;
}

TEST(ExperimentReportTest, ThePaperFormulationsClaimsFollowItsRuns) {
  const ClosedLoopOptions o;
  Args args;
  args.worlds = {};  // no pictures
  const std::string pics = ::testing::TempDir();
  bool ok = true;
  const std::string missed = ClosedLoopSection(
      {MadeUp(o, {0.2}), MadeUp(o, {0.2}, true, false), MadeUp(o, {0.2}, true, true)}, {}, args,
      pics, &ok);
  EXPECT_TRUE(Has(missed, "1 of these 2 runs did not reach the goal")) << missed;
  EXPECT_TRUE(Has(missed, "lingers by objectives it has passed")) << missed;
  EXPECT_TRUE(Has(missed, "1 of 2 runs reached the goal in the time given")) << missed;
  const std::string reached =
      ClosedLoopSection({MadeUp(o, {0.2}), MadeUp(o, {0.2}, true, true)}, {}, args, pics, &ok);
  EXPECT_TRUE(Has(reached, "0 of these 1 runs did not reach the goal")) << reached;
  EXPECT_FALSE(Has(reached, "lingers")) << reached;
  const std::string without = ClosedLoopSection({MadeUp(o, {0.2})}, {}, args, pics, &ok);
  EXPECT_FALSE(Has(without, "paper's formulation as written")) << without;
  EXPECT_FALSE(Has(without, "reached the goal in the time given")) << without;
}

TEST(ExperimentReportTest, TheDeviationsStateTheMarginsAndTheWorldsGeometry) {
  const ClosedLoopOptions o = Unusual();
  const std::string md = LoopDeviations({MadeUp(o, {0.2})}, ClosedLoopOptions());
  EXPECT_TRUE(Has(md, "a 0.25 m tracking margin (0.80 m)")) << md;
  EXPECT_TRUE(Has(md, "must keep 0.55 m")) << md;
  EXPECT_TRUE(Has(md, "closer than 0.45 m along a plan")) << md;
  // The heights come from the worlds: Pillars' patches stand above the path, the Shipwreck's
  // mission starts above its pass.
  SimWorld pillars;
  ASSERT_TRUE(MakeWorld("pillars", &pillars));
  const PassGeometry g = DescribePass(pillars);
  ASSERT_TRUE(g.found);
  EXPECT_GT(g.features_min, 0.3);
  EXPECT_TRUE(Has(md, "Pillars' feature regions lie")) << md;
}

TEST(ExperimentReportTest, RenderingTheReportCreatesNoDumpDirectory) {
  Args args;
  args.worlds = {};
  args.dump = ::testing::TempDir() + "/experiment_report_dump";
  args.timeout = 77;
  bool ok = true;
  const std::string md = ClosedLoopSection({}, {}, args, ::testing::TempDir(), &ok);
  EXPECT_EQ(LoopSettings(args).timeout, 77);
  EXPECT_NE(::access(args.dump.c_str(), F_OK), 0) << args.dump << " was created";
  EXPECT_TRUE(Has(md, "Closed loop in unknown environments")) << md;
}

TEST(ExperimentReportTest, APreambleStatesTheClearanceItGuarantees) {
  ClosedLoopOptions o;
  o.clearance = 0.85;
  EXPECT_TRUE(Has(Preamble(o), "at least d_safe (0.85 m)"));
}

}  // namespace
}  // namespace aquavis::sim::experiments
