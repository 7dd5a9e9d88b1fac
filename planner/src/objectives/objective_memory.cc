#include "aquavis/planner/objective_memory.h"

#include <algorithm>
#include <set>

#include "aquavis/planner/field_checks.h"

namespace aquavis {

Status ObjectiveMemoryOptions::Validate(const std::string& prefix,
                                        const std::string& capacity_field) const {
  if (capacity < 1) {
    return Status::InvalidArgument(prefix + capacity_field,
                                   "must be >= 1, got " + std::to_string(capacity));
  }
  return checks::CheckNonNegative(prefix + "merge_radius", merge_radius);
}

ObjectiveMemory::ObjectiveMemory(const ObjectiveMemoryOptions& options) : options_(options) {}

StatusOr<ObjectiveMemory> ObjectiveMemory::FromStored(std::vector<StoredObjective> stored,
                                                      const ObjectiveMemoryOptions& options) {
  AQUAVIS_RETURN_IF_ERROR(options.Validate("memory_options."));
  if (stored.size() > options.capacity) {
    return Status::InvalidArgument("objective_memory", "holds " + std::to_string(stored.size()) +
                                                           " objectives, more than capacity " +
                                                           std::to_string(options.capacity));
  }
  std::set<std::uint64_t> stamps;
  ObjectiveMemory m(options);
  for (std::size_t i = 0; i < stored.size(); ++i) {
    const std::string field = "objective_memory[" + std::to_string(i) + "]";
    if (!stored[i].position.allFinite()) {
      return Status::InvalidArgument(field + ".position", "coordinates must be finite");
    }
    AQUAVIS_RETURN_IF_ERROR(CheckObjectivePoints(field + ".points", stored[i].points,
                                                 field + ".normals", stored[i].normals));
    if (!stamps.insert(stored[i].stamp).second) {
      return Status::InvalidArgument(field + ".stamp",
                                     "duplicate stamp " + std::to_string(stored[i].stamp));
    }
    m.next_stamp_ = std::max(m.next_stamp_, stored[i].stamp + 1);
  }
  m.stored_ = std::move(stored);
  return m;
}

StatusOr<MemoryUpdateReport> ObjectiveMemory::Update(
    const std::vector<Eigen::Vector3d>& centroids) {
  return Update(ObjectivePoints::FromCentres(centroids));
}

StatusOr<MemoryUpdateReport> ObjectiveMemory::Update(
    const std::vector<ObjectivePoints>& centroids) {
  for (std::size_t i = 0; i < centroids.size(); ++i) {
    const std::string field = "centroids[" + std::to_string(i) + "]";
    if (!centroids[i].centre.allFinite()) {
      return Status::InvalidArgument(field, "coordinates must be finite");
    }
    AQUAVIS_RETURN_IF_ERROR(CheckObjectivePoints(field + ".points", centroids[i].points,
                                                 field + ".normals", centroids[i].normals));
  }
  MemoryUpdateReport report;
  const double r2 = options_.merge_radius * options_.merge_radius;
  for (const ObjectivePoints& o : centroids) {
    const Eigen::Vector3d& c = o.centre;
    // Rule 1: the closest stored objective within the merge radius (ties: lowest index).
    long closest = -1;
    double best = 0;
    for (std::size_t k = 0; k < stored_.size(); ++k) {
      const double d2 = (stored_[k].position - c).squaredNorm();
      if (d2 <= r2 && (closest < 0 || d2 < best)) {
        closest = static_cast<long>(k);
        best = d2;
      }
    }
    if (closest >= 0) {
      stored_[closest].position = c;
      stored_[closest].points = o.points;
      stored_[closest].normals = o.normals;
      stored_[closest].stamp = next_stamp_++;
      ++report.merged;
    } else if (stored_.size() < options_.capacity) {  // Rule 2
      stored_.push_back({c, next_stamp_++, o.points, o.normals});
      ++report.added;
    } else {  // Rule 3: replace the oldest (smallest stamp; stamps are unique)
      auto oldest = std::min_element(
          stored_.begin(), stored_.end(),
          [](const StoredObjective& a, const StoredObjective& b) { return a.stamp < b.stamp; });
      *oldest = {c, next_stamp_++, o.points, o.normals};
      ++report.replaced;
    }
  }
  return report;
}

std::vector<ObjectivePoints> ObjectiveMemory::Objectives() const {
  std::vector<ObjectivePoints> out;
  out.reserve(stored_.size());
  for (const auto& s : stored_) out.push_back({s.position, s.points, s.normals});
  return out;
}

std::vector<Eigen::Vector3d> ObjectiveMemory::Positions() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(stored_.size());
  for (const auto& s : stored_) out.push_back(s.position);
  return out;
}

}  // namespace aquavis
