// The soft minimum -tau log sum_j exp(-d_j / tau) of the visibility cost (Eq. gen_vis (5)) and the
// clearance constraints: below min d_j by at most tau log(count), smooth where the minimum changes.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace aquavis::internal {

/// Computed from the smallest value for stability; fills `weight` with its gradient d smin / d d_j
/// (non-negative, summing to one). `d` must not be empty.
inline double SoftMin(const std::vector<double>& d, double tau, std::vector<double>* weight) {
  const double lo = *std::min_element(d.begin(), d.end());
  weight->resize(d.size());
  double z = 0;
  for (std::size_t j = 0; j < d.size(); ++j) z += ((*weight)[j] = std::exp(-(d[j] - lo) / tau));
  for (double& w : *weight) w /= z;
  return lo - tau * std::log(z);
}

}  // namespace aquavis::internal
