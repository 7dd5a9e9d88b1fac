#include "aquavis/planner/objective_points.h"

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

}  // namespace aquavis
