// Point-cloud files for the CLI: PCD and PLY through PCL's readers (the only PCL in the client).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace aquavis::cli {

/// Reads x, y, z of every point of a .pcd or .ply file. False with `error` naming the file.
bool ReadCloud(const std::string& path, std::vector<Eigen::Vector3f>* points, std::string* error);

}  // namespace aquavis::cli
