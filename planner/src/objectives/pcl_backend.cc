// The only translation unit of the planner that includes PCL headers (they parse slowly).
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

#include "aquavis/planner/objective_extractor.h"
#include "objectives/dbscan_core.h"

namespace aquavis {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const PointCloud& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].x = points[i].x();
    (*cloud)[i].y = points[i].y();
    (*cloud)[i].z = points[i].z();
  }
  cloud->width = static_cast<std::uint32_t>(points.size());
  cloud->height = 1;
  cloud->is_dense = true;  // validated finite before we get here
  return cloud;
}

}  // namespace

namespace internal {

DbscanResult DbscanPclKdTree(const PointCloud& points, const DbscanOptions& params) {
  const auto cloud = ToPcl(points);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setSortedResults(false);
  tree.setInputCloud(cloud);
  const double eps2 = params.eps * params.eps;
  // FLANN compares float distances: search a hair wider, then apply the exact double test so the
  // neighbourhoods equal the other backends'. The floor keeps the squared float radius above
  // zero (FLANN's test is strict), so that coincident points still find each other at an eps
  // whose square underflows (fuzzing found eps = 5e-324).
  const double radius = std::max(params.eps * (1.0 + 1e-5), 1e-15);
  std::vector<int> idx;
  std::vector<float> d2;
  auto each = [&](std::size_t i, std::size_t first, auto&& pre, auto&& f) {
    tree.radiusSearch((*cloud)[i], radius, idx, d2);
    const Eigen::Vector3d pi = points[i].cast<double>();
    for (int j : idx) {
      const auto uj = static_cast<std::size_t>(j);
      if (uj >= first && pre(uj) && (points[j].cast<double>() - pi).squaredNorm() <= eps2 && f(uj))
        return;
    }
  };
  return RunDbscan(points.size(), params.min_points, nullptr, each);
}

}  // namespace internal

PointCloud VoxelFilter(const PointCloud& points, double voxel) {
  if (points.empty() || !(voxel > 0)) return points;
  const auto cloud = ToPcl(points);
  pcl::VoxelGrid<pcl::PointXYZ> filter;
  filter.setInputCloud(cloud);
  const float leaf = static_cast<float>(voxel);
  filter.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> out;
  filter.filter(out);
  PointCloud result;
  result.reserve(out.size());
  for (const auto& p : out) result.emplace_back(p.x, p.y, p.z);
  return result;
}

}  // namespace aquavis
