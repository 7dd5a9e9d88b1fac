// An objective as visibility sees it (visibility.h): its centre and its representative points.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "aquavis/planner/status.h"

namespace aquavis {

/// Most representative points one objective may carry (ExtractionOptions::objective_points,
/// stored objectives coming back in a request).
constexpr std::size_t kMaxObjectivePoints = 256;

/// An objective as visibility sees it: its centre (what the optimizer's d_obj pulls towards, Eq.
/// gen_vis) and its representative points (world frame, metres). Empty points: the centre alone.
struct ObjectivePoints {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;

  /// Each centre its own one point (user objectives, old clients' stored objectives).
  static std::vector<ObjectivePoints> FromCentres(const std::vector<Eigen::Vector3d>& centres);
  /// The centres, in order.
  static std::vector<Eigen::Vector3d> Centres(const std::vector<ObjectivePoints>& objectives);
};

/// At most kMaxObjectivePoints, every one finite; errors name `field` ("... holds N points, more
/// than 256") or `field[k]` ("coordinates must be finite").
Status CheckObjectivePoints(const std::string& field, const std::vector<Eigen::Vector3d>& points);

/// Farthest-point subsample: from points[first], repeatedly the point farthest from those chosen
/// (ties: the lowest index), until k are chosen or every remaining point lies within
/// sqrt(min_gap2) of a chosen one. Deterministic.
std::vector<Eigen::Vector3d> FarthestPointSubsample(const std::vector<Eigen::Vector3d>& points,
                                                    std::size_t first, std::size_t k,
                                                    double min_gap2 = 0);

}  // namespace aquavis
