// An objective as visibility sees it (visibility.h): its centre and its representative points.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "aquavis/status/status.h"

namespace aquavis {

/// Most representative points one objective may carry (ExtractionOptions::objective_points,
/// stored objectives coming back in a request).
constexpr std::size_t kMaxObjectivePoints = 256;

/// An objective as visibility sees it: its centre (what the optimizer's d_obj pulls towards, Eq.
/// gen_vis), its representative points (world frame, metres; empty: the centre alone) and, where
/// defined, the surface normal at each point (empty, or one per point; each a unit vector, or
/// zero where the points around it are not a surface). A normal is a line, not a side: which side
/// a point is seen from is decided by the obstacles (visibility.h).
struct ObjectivePoints {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;

  /// normals[k], or zero when there is none.
  Eigen::Vector3d NormalAt(std::size_t k) const {
    return k < normals.size() ? normals[k] : Eigen::Vector3d::Zero();
  }

  /// Each centre its own one point (user objectives, old clients' stored objectives).
  static std::vector<ObjectivePoints> FromCentres(const std::vector<Eigen::Vector3d>& centres);
  /// The centres, in order.
  static std::vector<Eigen::Vector3d> Centres(const std::vector<ObjectivePoints>& objectives);
};

/// At most kMaxObjectivePoints, every one finite; errors name `field` ("... holds N points, more
/// than 256") or `field[k]` ("coordinates must be finite"). `normals`: empty or one per point
/// (error names `normals_field`), each of unit length within 1e-3 or zero
/// (`normals_field[k]`).
Status CheckObjectivePoints(const std::string& field, const std::vector<Eigen::Vector3d>& points,
                            const std::string& normals_field = "normals",
                            const std::vector<Eigen::Vector3d>& normals = {});

/// Points a normal needs around it (SurfaceNormals).
constexpr std::size_t kMinNormalPoints = 6;
/// The largest ratio of the covariance's smallest eigenvalue to its middle one that is still a
/// surface (SurfaceNormals): above it the points around are a blob, not a sheet.
constexpr double kMaxNormalFlatness = 0.1;

/// The surface normal at each of `at` from the points of `cloud` within `radius` of it: the
/// eigenvector of their covariance's smallest eigenvalue (a plane fitted by least squares), when
/// at least kMinNormalPoints lie there, the middle eigenvalue is not zero (not a line) and the
/// smallest is at most kMaxNormalFlatness of the middle one; else zero. Unit length; the sign
/// makes the largest-magnitude component positive (deterministic; the side is not known).
std::vector<Eigen::Vector3d> SurfaceNormals(const std::vector<Eigen::Vector3d>& cloud,
                                            const std::vector<Eigen::Vector3d>& at, double radius);

/// Farthest-point subsample: from points[first], repeatedly the point farthest from those chosen
/// (ties: the lowest index), until k are chosen or every remaining point lies within
/// sqrt(min_gap2) of a chosen one. Deterministic.
std::vector<Eigen::Vector3d> FarthestPointSubsample(const std::vector<Eigen::Vector3d>& points,
                                                    std::size_t first, std::size_t k,
                                                    double min_gap2 = 0);

}  // namespace aquavis
