#include "aquavis/planner/objective_points.h"

#include <algorithm>
#include <limits>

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

Status CheckObjectivePoints(const std::string& field, const std::vector<Eigen::Vector3d>& points) {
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
  return Status::Ok();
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
