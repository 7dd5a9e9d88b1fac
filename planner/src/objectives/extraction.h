// Objective extraction for input already checked: a ValidatedPlanRequest's feature cloud is
// finite and its ExtractionOptions valid, so the plan does not scan the cloud again.
#pragma once

#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/prepared_cloud.h"

namespace aquavis::internal {

/// ExtractObjectives without its checks of `options` (ExtractionOptions::Validate) and of the
/// features' finiteness, which the caller guarantees. The data-dependent checks stay (the
/// prefilter's cell count against the cloud's extent, DBSCAN's grid size).
StatusOr<ExtractionResult> ExtractFromCheckedInput(const PointCloud& features,
                                                   const ExtractionOptions& options,
                                                   ObjectiveMemory* memory);

/// ExtractFromCheckedInput on a prepared cloud's points, the clusters memoized per option set
/// (the memory update runs every time): the same result.
StatusOr<ExtractionResult> ExtractFromPrepared(const PreparedCloud& features,
                                               const ExtractionOptions& options,
                                               ObjectiveMemory* memory);

}  // namespace aquavis::internal
