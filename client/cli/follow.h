// `aquavis follow`: the paper's replanning loop between a source of odometry and point clouds and
// the vehicle's waypoint follower.
//
// Source: a replay file, one JSON object per line, in time order:
//   {"t": 1.5, "position": [x, y, z], "orientation": [w, x, y, z], "points": [[x, y, z], ...]}
// ("orientation" and "points" optional; points are world-frame returns sensed at that time and
// join the accumulated map, de-duplicated on a 5 cm grid, which is sent as the obstacle cloud and,
// as in the paper, as the feature cloud).
// Replanning: at the first record, then whenever `period` seconds (record time) have passed since
// the last plan or the vehicle has moved `distance` metres since it; the objective memory is
// carried between plans (ReplanningSession).
// Sink: each new safe plan goes out as one JSON line
//   {"seq": 1, "plan_id": 1, "stamp": 1.5, "waypoints": [{"x":..,"y":..,"z":..,"roll":..}, ...]}
// over UDP (one datagram per message), TCP, or stdout. seq counts messages, plan_id the plans.
// A failed replan (server unreachable, an error, NO_SAFE_TRAJECTORY) sends nothing: the follower
// keeps the last safe plan, and the log (stderr) says so.
// Exit status: 0 every replan succeeded; 3 some failed but a safe plan was delivered; 4 no safe
// plan was ever delivered; 2 bad flags or files.
#pragma once

#include <string>

#include "aquavis/client/client.h"

namespace aquavis::cli {

struct FollowOptions {
  std::string replay;           ///< the replay file
  std::string sink = "stdout";  ///< "udp:HOST:PORT", "tcp:HOST:PORT" or "stdout"
  double period = 2.0;          ///< seconds between replans, > 0
  double distance = 1.0;        ///< metres travelled that trigger a replan, > 0
};

/// Runs the loop; returns the exit status above. `error` is set for status 2.
int Follow(client::Client* client, const v1::PlanRequest& base, const FollowOptions& options,
           std::string* error);

}  // namespace aquavis::cli
