// PreparedCloud (prepared_cloud.h): a plan from a prepared cloud answers exactly what the plan
// from its points does, and a second plan reuses the first's voxel count and clusters.
#include "aquavis/planner/prepared_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aquavis/planner/planner.h"
#include "aquavis/scenes/builtin_scenes.h"
#include "aquavis/scenes/hard_scenes.h"

namespace aquavis {
namespace {

PlanRequest RequestFor(const BuiltinScene& s) {
  PlanRequest r;
  r.start = s.start;
  r.goal = s.goal;
  r.scene = s.scene;
  r.planner.time_budget = 120;  // no time cut: the same plan under sanitizers
  return r;
}

void ExpectSamePlan(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].position, b.trajectory[i].position) << "state " << i;
    EXPECT_EQ(a.trajectory[i].orientation.coeffs(), b.trajectory[i].orientation.coeffs());
  }
  EXPECT_EQ(a.metrics.m, b.metrics.m);
  EXPECT_EQ(a.metrics.min_segment_clearance, b.metrics.min_segment_clearance);
  EXPECT_EQ(a.map.voxels_out, b.map.voxels_out);
  EXPECT_EQ(a.map.voxels_closed, b.map.voxels_closed);
  ASSERT_EQ(a.objectives.size(), b.objectives.size());
  for (std::size_t i = 0; i < a.objectives.size(); ++i) EXPECT_EQ(a.objectives[i], b.objectives[i]);
  EXPECT_EQ(a.extraction.cluster_sizes, b.extraction.cluster_sizes);
}

TEST(PreparedCloudTest, APlanFromAPreparedCloudIsThePlanFromItsPointsAndReusesItsWork) {
  const BuiltinScene cloud = SurfaceCloudForm(*MakeBuiltinScene("seabed_pillars"), 0.05, 0.1);
  ASSERT_GT(cloud.scene.obstacle_cloud.size(), 10000u);
  PlanRequest plain = RequestFor(cloud);
  plain.scene.feature_cloud = plain.scene.obstacle_cloud;  // the service's "absent features"
  const PlanResult expected = Planner::Plan(plain);
  ASSERT_TRUE(IsSafe(expected.outcome)) << expected.reason;
  ASSERT_FALSE(expected.objectives.empty());

  auto prepared = PreparedCloud::Create(cloud.scene.obstacle_cloud, "scene.obstacle_cloud");
  ASSERT_TRUE(prepared.ok());
  PlanRequest by_ref = RequestFor(cloud);
  by_ref.scene.obstacle_cloud.clear();
  by_ref.scene.feature_cloud.clear();
  by_ref.scene.prepared_obstacles = *prepared;
  by_ref.scene.prepared_features = *prepared;  // one cloud for both, as the service shares it
  const std::size_t bytes_before = (*prepared)->bytes();
  const PlanResult first = Planner::Plan(by_ref);
  ASSERT_TRUE(IsSafe(first.outcome)) << first.reason;
  ExpectSamePlan(first, expected);
  EXPECT_EQ((*prepared)->memo_hits(), 0u);
  EXPECT_GT((*prepared)->bytes(), bytes_before);  // the occupancy and clusters are counted
  ExpectSamePlan(Planner::Plan(by_ref), expected);
  EXPECT_EQ((*prepared)->memo_hits(), 3u);  // the voxel count, the interpretation, the clusters
}

TEST(PreparedCloudTest, AnUnfitPointIsRefusedByItsIndexAndBothFormsAtOnceAreRefused) {
  PointCloud points(5, Eigen::Vector3f(1, 2, 3));
  points[3].y() = std::numeric_limits<float>::quiet_NaN();
  auto bad = PreparedCloud::Create(points, "scene.obstacle_cloud");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "scene.obstacle_cloud[3]: coordinates must be finite");
  points[3].y() = 2e5;
  EXPECT_FALSE(PreparedCloud::Create(points, "c").ok());
  points[3].y() = 2;
  Scene scene;
  scene.obstacle_cloud = points;
  scene.prepared_obstacles = *PreparedCloud::Create(points, "c");
  const Status both = scene.Validate("scene.");
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.message().find("scene.obstacle_cloud"), std::string::npos) << both.message();
}

}  // namespace
}  // namespace aquavis
