// Pictures of a plan, the shape of the paper's Figure 7 panels, drawn with aquavis::plot so that
// a reader can tell metres and what each line is: a top view (x right, y up) and a side view
// (x right, z up), both to one scale with axes in metres, a scale bar, a legend and a title
// (scene, mode, outcome, M, length, clearance); obstacles, obstacle points (at most 4000 drawn),
// objectives, start and goal, the trajectory with each segment coloured by whether its first
// state sees an objective (green) or not (red), each state's camera direction (the first
// camera's axis, 0.6 m); and the visible objectives per state as a chart with axes.
// With PictureOptions::compare, the other mode's plan (AquaNav beside AquaVis, or the reverse)
// is overlaid dashed in every picture and summed up in the title.
// Elements carry ids and classes so that tools and tests can find them: #trajectory and
// #trajectory-compare (polylines), .segment.seeing / .segment.blind (.compare), .state, .obstacle,
// .point, .objective, .start, .goal, .camera.seeing / .camera.blind, .bar (data-visible); the
// frame's classes are aquavis/plot/figure.h's.
#pragma once

#include <string>

#include "aquavis/v1/planner_service.pb.h"

namespace aquavis::cli {

struct PictureOptions {
  std::string title;                          ///< the scene's name in the title; "" -> "plan"
  const v1::PlanResponse* compare = nullptr;  ///< the other mode's plan of the same request
};

/// Writes DIR/top.svg, DIR/side.svg and DIR/visibility.svg. False with `error` on a file error.
bool WriteSvg(const v1::PlanRequest& request, const v1::PlanResponse& response,
              const std::string& dir, const PictureOptions& options, std::string* error);

}  // namespace aquavis::cli
