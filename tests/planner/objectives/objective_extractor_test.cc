#include "aquavis/planner/objective_extractor.h"

#include <gtest/gtest.h>

#include <random>

namespace aquavis {
namespace {

PointCloud Blob(const Eigen::Vector3f& c, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  PointCloud p;
  for (int i = 0; i < n; ++i) p.push_back(c + Eigen::Vector3f(u(rng), u(rng), u(rng)));
  return p;
}

TEST(ObjectiveExtractorTest, CentroidsOfClustersGoIntoMemory) {
  PointCloud p = Blob({1, 0, 0}, 50, 1);
  const PointCloud q = Blob({4, 2, 0}, 30, 2);
  p.insert(p.end(), q.begin(), q.end());
  p.emplace_back(10, 10, 10);  // noise
  ObjectiveMemory memory;
  auto r = ExtractObjectives(p, ExtractionOptions{}, &memory);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->centroids.size(), 2u);
  EXPECT_EQ(r->cluster_sizes, (std::vector<int>{50, 30}));
  EXPECT_LT((r->centroids[0] - Eigen::Vector3d(1, 0, 0)).norm(), 0.02);
  EXPECT_LT((r->centroids[1] - Eigen::Vector3d(4, 2, 0)).norm(), 0.02);
  EXPECT_EQ(memory.size(), 2u);
  EXPECT_EQ(r->memory_report.added, 2);
  // The centroid is the exact mean of the cluster's points.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < 50; ++i) mean += p[i].cast<double>();
  EXPECT_NEAR((r->centroids[0] - mean / 50).norm(), 0.0, 1e-12);
}

TEST(ObjectiveExtractorTest, UserObjectivesSitBesideExtractedOnes) {
  ObjectiveMemory memory;
  ASSERT_TRUE(memory.Update({Eigen::Vector3d(1, 2, 3)}).ok());
  auto all = CombineObjectives(memory, {Eigen::Vector3d(7, 8, 9)});
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[1], Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(CombineObjectives(memory, {Eigen::Vector3d(NAN, 0, 0)}).status().message(),
            "user_objectives[0]: coordinates must be finite");
}

TEST(ObjectiveExtractorTest, EmptyCloudGivesNoObjectivesNotAnError) {
  ObjectiveMemory memory;
  auto r = ExtractObjectives({}, ExtractionOptions{}, &memory);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->centroids.empty());
  EXPECT_EQ(memory.size(), 0u);
}

TEST(ObjectiveExtractorTest, BadInputNamesTheField) {
  ObjectiveMemory memory;
  PointCloud p = Blob({0, 0, 0}, 10, 3);
  p[4].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(ExtractObjectives(p, ExtractionOptions{}, &memory).status().message(),
            "feature_cloud[4]: coordinates must be finite");
  ExtractionOptions bad;
  bad.dbscan.eps = -0.2;
  EXPECT_EQ(ExtractObjectives(Blob({0, 0, 0}, 10, 3), bad, &memory).status().message(),
            "eps: must be finite and > 0, got -0.2");
}

TEST(ObjectiveExtractorTest, VoxelPrefilterReducesPointsAndKeepsClusters) {
  const PointCloud p = Blob({2, 2, 2}, 2000, 4);
  ExtractionOptions opt;
  opt.prefilter_voxel = 0.02;
  ObjectiveMemory memory;
  auto r = ExtractObjectives(p, opt, &memory);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(r->points_used, p.size());
  EXPECT_GT(r->points_used, 50u);
  ASSERT_EQ(r->centroids.size(), 1u);
  EXPECT_LT((r->centroids[0] - Eigen::Vector3d(2, 2, 2)).norm(), 0.02);
}

TEST(ObjectiveExtractorTest, APrefilterTooFineForTheCloudIsRefusedBeforePcl) {
  // Found by the request and DBSCAN fuzzers: past 2^31 - 1 cells PCL's VoxelGrid returned a copy
  // that our build then freed wrongly (ASan). 2 km at 0.1 mm is 2e7 cells along x alone, cubed.
  PointCloud cloud = {{0, 0, 0}, {2000, 2000, 2000}};
  ExtractionOptions o;
  o.prefilter_voxel = 1e-4;
  const auto r = ExtractObjectives(cloud, o, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("prefilter_voxel: too small for the feature cloud's extent"),
            std::string::npos)
      << r.status().message();
  o.prefilter_voxel = 10.0;  // 201^3 cells
  const auto coarse = ExtractObjectives(cloud, o, nullptr);
  EXPECT_TRUE(coarse.ok()) << coarse.status().message();
}

}  // namespace
}  // namespace aquavis
