// The paper's bounded set V of visual objectives ("Extracting Visual Objectives"). Plain data that
// goes out in a response and comes back in the next request; the service keeps no state.
//
// Update rule, for each new centroid c in order:
//   1. if some stored objective lies within merge_radius of c, the closest one (ties: lowest index)
//      takes c as its centre (and c's representative points, visibility.h) and is stamped as
//      newest;
//   2. else, while fewer than `capacity` objectives are stored, c is appended;
//   3. else c replaces the oldest objective (smallest stamp, i.e. least recently added or updated,
//      which favours locality as the paper intends).
// Stamps are a counter inside the memory (the next stamp is 1 + the largest stored), so the rule
// is deterministic and depends on nothing but the memory's contents and the input.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "aquavis/planner/objective_points.h"
#include "aquavis/status/status.h"

namespace aquavis {

struct ObjectiveMemoryOptions {
  std::size_t capacity = 15;  ///< m, maximum stored objectives, >= 1 (paper: 15)
  double merge_radius = 0.5;  ///< metres, >= 0 (paper: 0.5 m)

  /// Errors name prefix + capacity_field and prefix + "merge_radius".
  Status Validate(const std::string& prefix = "",
                  const std::string& capacity_field = "capacity") const;
};

struct StoredObjective {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world frame, metres
  std::uint64_t stamp = 0;                             ///< larger = more recent; unique
  /// The cluster's representative points (visibility.h), at most kMaxObjectivePoints; empty:
  /// the position alone (an old client's memory).
  std::vector<Eigen::Vector3d> points;
  /// Their surface normals (ObjectivePoints::normals): empty, or one per point.
  std::vector<Eigen::Vector3d> normals;
};

struct MemoryUpdateReport {
  int merged = 0;    ///< rule 1
  int added = 0;     ///< rule 2
  int replaced = 0;  ///< rule 3
};

class ObjectiveMemory {
 public:
  explicit ObjectiveMemory(const ObjectiveMemoryOptions& options = {});

  /// Restores a memory from data returned earlier. Errors (field under "objective_memory"):
  /// non-finite positions, duplicate stamps, more objectives than capacity, invalid options.
  static StatusOr<ObjectiveMemory> FromStored(std::vector<StoredObjective> stored,
                                              const ObjectiveMemoryOptions& options);

  /// Applies the update rule to every centroid in order. Centroids must be finite (checked:
  /// InvalidArgument naming "centroids[i]").
  StatusOr<MemoryUpdateReport> Update(const std::vector<Eigen::Vector3d>& centroids);
  /// The same, each centroid with its representative points (errors name
  /// "centroids[i].points[k]").
  StatusOr<MemoryUpdateReport> Update(const std::vector<ObjectivePoints>& centroids);

  const std::vector<StoredObjective>& stored() const { return stored_; }
  std::vector<Eigen::Vector3d> Positions() const;
  /// Positions with their points, in order.
  std::vector<ObjectivePoints> Objectives() const;
  const ObjectiveMemoryOptions& options() const { return options_; }
  std::size_t size() const { return stored_.size(); }

 private:
  ObjectiveMemoryOptions options_;
  std::vector<StoredObjective> stored_;
  std::uint64_t next_stamp_ = 1;
};

}  // namespace aquavis
