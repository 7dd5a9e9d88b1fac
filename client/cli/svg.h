// Pictures of a plan, the shape of the paper's Figure 7 panels, drawn with aquavis::plot so that
// a reader can tell metres and what each line is: a top view (x right, y up) and a side view
// (x right, z up), both to one scale with axes in metres, a scale bar, a legend and a title
// (scene, mode, outcome, M, length, clearance); objectives, start and goal, the trajectory with
// each segment coloured by whether its first state sees an objective (green) or not (red), each
// state's camera direction (the first camera's axis, 0.6 m); and the visible objectives per state
// as a chart with axes.
// Obstacles by depth: each view looks along one axis (the top view along z, the side view along
// y); what lies within 0.5 m of the route's range along that axis (the band) is drawn filled,
// cut to the band (a box's or prism's exact section, a mesh's as the hull of its section, a
// sphere's circle), and an obstacle reaching beyond the band also as a dashed outline of its
// whole projection: a seabed under the route is an outline in the top view, not a grey slab the
// route seems to run inside. Map points are drawn only in the band (at most 4000). The views fit
// the route, the objectives and every obstacle and map point within 3 m of them (larger ones cut
// there). The legend lists only what the view drew.
// With PictureOptions::compare, the other mode's plan (AquaNav beside AquaVis, or the reverse)
// is overlaid dashed in every picture and summed up in the title.
// Elements carry ids and classes so that tools and tests can find them: #trajectory and
// #trajectory-compare (polylines), .segment.seeing / .segment.blind (.compare), .state, .obstacle
// (filled; .obstacle.outside: the dashed outline), .point, .objective, .start, .goal,
// .camera.seeing / .camera.blind, .bar (data-visible); the frame's classes are
// aquavis/plot/figure.h's.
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
