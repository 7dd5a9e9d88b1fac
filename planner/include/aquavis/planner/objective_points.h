// An objective as visibility sees it (visibility.h): its centre and its representative points.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace aquavis {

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

}  // namespace aquavis
