// A cloud described as a change of another (the service's CloudDelta, proto types.proto): the
// base's points outside every removed box, in their order, then the added points. Applied to a
// PreparedCloud, the base's memoized voxel counts (one per voxel size) are carried over
// incrementally: the removed points' counts subtracted and the added points' merged in, which
// is exactly what counting the result's points gives (tests/planner/collision/cloud_delta_test.cc),
// at the cost of the change rather than of the map.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "aquavis/planner/point_cloud.h"
#include "aquavis/planner/prepared_cloud.h"
#include "aquavis/status/status.h"

namespace aquavis {

struct CloudChange {
  /// Axis-aligned boxes, world frame, metres; a point on a box's boundary is inside (removed).
  std::vector<Eigen::AlignedBox3d> removed;
  PointCloud added;  ///< appended after the base's kept points
};

/// The changed cloud, prepared (its points validated: errors name `field` + ".added[i]"), with
/// the base's voxel counts carried over.
StatusOr<std::shared_ptr<const PreparedCloud>> ApplyChange(const PreparedCloud& base,
                                                           const CloudChange& change,
                                                           const std::string& field);

}  // namespace aquavis
