// `aquavis plan --html FILE`: one self-contained HTML file that shows a plan in 3D — no network at
// view time, no library: the viewer (viewer/viewer.js, embedded at build time) projects and
// depth-sorts on a 2D canvas itself. It shows the scene (obstacle primitives shaded, the obstacle
// cloud and the feature cloud subsampled to at most kMaxViewerPoints each), the objectives, the
// start and goal, a 1 m grid below the scene and an x-y-z triad, and the trajectory with each
// state's body box, green where the state sees an objective and red where not; the camera frusta
// of one state (the slider's, bold; it starts at the first state seeing the most objectives), of
// every state on demand (a check box, or #frusta=all in the address; #state=N picks the state);
// the compared plan (PictureOptions::compare) dashed. Orbit (drag), pan (shift- or right-drag),
// zoom (wheel), home/top/side views, layer switches, the slider's state's pose, visibility and
// clearance, and a side panel with each plan's metrics.
#pragma once

#include <cstddef>
#include <string>

#include "aquavis/v1/planner_service.pb.h"
#include "svg.h"

namespace aquavis::cli {

inline constexpr std::size_t kMaxViewerPoints = 20000;

/// Writes the viewer to `path`. False with `error` on a file error.
bool WriteHtml(const v1::PlanRequest& request, const v1::PlanResponse& response,
               const std::string& path, const PictureOptions& options, std::string* error);

/// The viewer's script (viewer/viewer.js), embedded at build time.
extern const char kViewerJs[];

}  // namespace aquavis::cli
