#include "cloud_files.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <cmath>

namespace aquavis::cli {

bool ReadCloud(const std::string& path, std::vector<Eigen::Vector3f>* points, std::string* error) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const auto ends = [&](const char* ext) {
    const std::string e(ext);
    return path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  int rc = -1;
  if (ends(".pcd")) {
    rc = pcl::io::loadPCDFile(path, cloud);
  } else if (ends(".ply")) {
    rc = pcl::io::loadPLYFile(path, cloud);
  } else {
    *error = path + ": not a .pcd or .ply file";
    return false;
  }
  if (rc < 0) {
    *error = path + ": cannot read (PCL error " + std::to_string(rc) + ")";
    return false;
  }
  points->clear();
  points->reserve(cloud.size());
  for (const pcl::PointXYZ& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      continue;  // PCD NaN = no return
    points->emplace_back(p.x, p.y, p.z);
  }
  return true;
}

}  // namespace aquavis::cli
