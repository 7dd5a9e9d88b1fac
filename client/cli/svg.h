// Pictures of a plan, the shape of the paper's Figure 7 panels: a top view (x right, y up) and a
// side view (x right, z up) with obstacles, obstacle points, objectives, the trajectory and each
// state's camera direction (green: sees an objective, red: sees none), and the number of visible
// objectives per state. Elements carry ids and classes so that tools and tests can find them:
// #trajectory, .obstacle, .point, .objective, .camera.seeing / .camera.blind, .bar.
#pragma once

#include <string>

#include "aquavis/v1/planner_service.pb.h"

namespace aquavis::cli {

/// Writes DIR/top.svg, DIR/side.svg and DIR/visibility.svg. False with `error` on a file error.
bool WriteSvg(const v1::PlanRequest& request, const v1::PlanResponse& response,
              const std::string& dir, std::string* error);

}  // namespace aquavis::cli
