// The choice of the planner's answer among the safe trajectories its attempts produced (internal).
//
// The baseline is the AquaNav-phase answer: the first candidate of that phase whose solve
// converged, else its cheapest. A visibility-phase candidate replaces it only if it sees at least
// as much (M not below the baseline's), and then the cheapest such by the AquaVis cost. So the
// AquaVis answer is never below AquaNav's on the same request in M, and never refused where
// AquaNav's phase found a safe trajectory.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "aquavis/planner/pose.h"

namespace aquavis::internal {

struct Candidate {
  Trajectory trajectory;
  std::string initialization;  ///< the warm start its chain of solves began from
  bool converged = false;      ///< its last solve converged (or was acceptable)
  bool refined = false;        ///< from the visibility phase (false: the AquaNav phase)
  double cost = 0;             ///< the request's cost (AquaVis weights) at the trajectory
  double m = 0;                ///< its M (Eq. eq_M_exec (1))
};

/// Index of the answer in `safe` (every entry passed the safety check), nullopt when empty.
std::optional<std::size_t> ChooseAnswer(const std::vector<Candidate>& safe);

/// Index of the baseline (see above) in `safe`, nullopt without AquaNav-phase candidates.
std::optional<std::size_t> Baseline(const std::vector<Candidate>& safe);

}  // namespace aquavis::internal
