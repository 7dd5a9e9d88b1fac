#include "planning/answer_choice.h"

namespace aquavis::internal {

std::optional<std::size_t> Baseline(const std::vector<Candidate>& safe) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < safe.size(); ++i) {
    if (safe[i].refined) continue;
    if (safe[i].converged) return i;
    if (!best || safe[i].cost < safe[*best].cost) best = i;
  }
  return best;
}

std::optional<std::size_t> ChooseAnswer(const std::vector<Candidate>& safe) {
  const std::optional<std::size_t> base = Baseline(safe);
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < safe.size(); ++i) {
    if (!safe[i].refined) continue;
    if (base && safe[i].m < safe[*base].m) continue;
    // Converged refinements first, then cost.
    if (!best || (safe[i].converged && !safe[*best].converged) ||
        (safe[i].converged == safe[*best].converged && safe[i].cost < safe[*best].cost)) {
      best = i;
    }
  }
  return best ? best : base;
}

}  // namespace aquavis::internal
