#include "aquavis/planner/objective_points.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "aquavis/planner/field_checks.h"

namespace aquavis {

std::vector<ObjectivePoints> ObjectivePoints::FromCentres(
    const std::vector<Eigen::Vector3d>& centres) {
  std::vector<ObjectivePoints> out(centres.size());
  for (std::size_t i = 0; i < centres.size(); ++i) out[i].centre = centres[i];
  return out;
}

std::vector<Eigen::Vector3d> ObjectivePoints::Centres(
    const std::vector<ObjectivePoints>& objectives) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(objectives.size());
  for (const ObjectivePoints& o : objectives) out.push_back(o.centre);
  return out;
}

Status CheckObjectivePoints(const std::string& field, const std::vector<Eigen::Vector3d>& points,
                            const std::string& normals_field,
                            const std::vector<Eigen::Vector3d>& normals) {
  if (points.size() > kMaxObjectivePoints) {
    return Status::InvalidArgument(field, "holds " + std::to_string(points.size()) +
                                              " points, more than " +
                                              std::to_string(kMaxObjectivePoints));
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!points[k].allFinite()) {
      return Status::InvalidArgument(field + "[" + std::to_string(k) + "]",
                                     "coordinates must be finite");
    }
  }
  if (!normals.empty() && normals.size() != points.size()) {
    return Status::InvalidArgument(
        normals_field, "has " + std::to_string(normals.size()) + " normals for " +
                           std::to_string(points.size()) + " points (empty or one each)");
  }
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const double n = normals[k].norm();
    if (!normals[k].allFinite() || (n != 0 && std::abs(n - 1) > 1e-3)) {
      return Status::InvalidArgument(
          normals_field + "[" + std::to_string(k) + "]",
          "must be a unit vector or zero (no normal), got length " + checks::Num(n));
    }
  }
  return Status::Ok();
}

std::vector<Eigen::Vector3d> SurfaceNormals(const std::vector<Eigen::Vector3d>& cloud,
                                            const std::vector<Eigen::Vector3d>& at, double radius) {
  std::vector<Eigen::Vector3d> out(at.size(), Eigen::Vector3d::Zero());
  const double r2 = radius * radius;
  for (std::size_t k = 0; k < at.size(); ++k) {
    // The covariance about the neighbours' mean, accumulated in one pass relative to at[k]
    // (the neighbourhood is small, so the shifted sums keep their precision).
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    std::size_t n = 0;
    for (const Eigen::Vector3d& q : cloud) {
      const Eigen::Vector3d d = q - at[k];
      if (d.squaredNorm() > r2) continue;
      sum += d;
      outer += d * d.transpose();
      ++n;
    }
    if (n < kMinNormalPoints) continue;
    const Eigen::Vector3d mean = sum / double(n);
    const Eigen::Matrix3d cov = outer / double(n) - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.info() != Eigen::Success) continue;
    const Eigen::Vector3d& lambda = eig.eigenvalues();  // ascending
    if (!(lambda[1] > 0) || lambda[0] > kMaxNormalFlatness * lambda[1]) continue;
    Eigen::Vector3d normal = eig.eigenvectors().col(0).normalized();
    Eigen::Index largest = 0;
    normal.cwiseAbs().maxCoeff(&largest);
    if (normal[largest] < 0) normal = -normal;
    out[k] = normal;
  }
  return out;
}

std::vector<Eigen::Vector3d> FarthestPointSubsample(const std::vector<Eigen::Vector3d>& points,
                                                    std::size_t first, std::size_t k,
                                                    double min_gap2) {
  std::vector<Eigen::Vector3d> out;
  if (points.empty()) return out;
  std::vector<double> gap(points.size(), std::numeric_limits<double>::infinity());
  std::size_t next = first;
  const std::size_t want = std::min(k, points.size());
  while (out.size() < want) {
    const Eigen::Vector3d& p = points[next];
    out.push_back(p);
    double best = -1;
    for (std::size_t i = 0; i < points.size(); ++i) {
      gap[i] = std::min(gap[i], (points[i] - p).squaredNorm());
      if (gap[i] > best) best = gap[i], next = i;
    }
    if (best <= min_gap2) break;  // every point within the gap of a chosen one
  }
  return out;
}

}  // namespace aquavis
