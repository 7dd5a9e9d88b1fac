// Shared by the planning benchmarks: order statistics and the benchmark request (15 objectives).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "aquavis/planner/planner.h"
#include "aquavis/scenes/builtin_scenes.h"

namespace aquavis::bench {

struct Stats {
  double median, p95, max;
};
inline Stats Summarize(std::vector<double> v) {
  if (v.empty()) return {NAN, NAN, NAN};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, std::size_t(std::lround(q * double(v.size() - 1))))];
  };
  return {at(0.5), at(0.95), v.back()};
}

/// Pads the objectives to 15 with user objectives taken evenly from the feature cloud.
inline PlanRequest Request(const BuiltinScene& s, int states = 30) {
  PlanRequest r;
  r.start = s.start;
  r.goal = s.goal;
  r.scene = s.scene;
  r.optimizer.states = states;
  ObjectiveMemory m;
  auto e = ExtractObjectives(s.scene.feature_cloud, {}, &m);
  const int extracted = e.ok() ? int(m.size()) : 0;
  const int pad = std::max(0, 15 - extracted);
  const std::size_t nf = s.scene.feature_cloud.size();
  for (int k = 0; k < pad && nf > 0; ++k) {
    r.user_objectives.push_back(
        {s.scene.feature_cloud[(k * 7919 + 13) % nf].cast<double>(), {}, {}});
  }
  return r;
}

}  // namespace aquavis::bench
